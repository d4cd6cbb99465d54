// The live study page: asks status.json every few seconds and draws it (docs/live-page.md).
// Every value from the document goes into the page as text, never as markup.
'use strict';

(function () {
  const params = new URLSearchParams(window.location.search);
  // The token comes in the address once; it is kept for this tab only and taken out of the
  // address bar, so that it is not left in the history or copied with the address.
  let token = params.get('token');
  if (token) {
    try { window.sessionStorage.setItem('vivfarm-token', token); } catch (e) { /* storage off: keep it in memory */ }
    params.delete('token');
    const rest = params.toString();
    window.history.replaceState(null, '', window.location.pathname + (rest ? '?' + rest : ''));
  } else {
    try { token = window.sessionStorage.getItem('vivfarm-token'); } catch (e) { token = null; }
  }
  const refreshS = Math.max(0.25, Number(params.get('refresh')) || 2);

  const $ = (id) => document.getElementById(id);
  const live = { updates: 0, failures: 0, document: null, charts: [], mapKey: '' };
  window.vivfarmLive = live;

  function fmt(v, digits) {
    if (v === null || v === undefined || Number.isNaN(v)) return '-';
    const d = digits === undefined ? 4 : digits;
    const x = Number(v);
    const a = Math.abs(x);
    if (x === 0 || (a >= 1e-3 && a < 1e6)) return String(Number(x.toPrecision(d)));
    return x.toExponential(d - 1);
  }
  function pct(v) {
    if (v === null || v === undefined) return '-';
    return (v > 0 ? '+' : '') + v.toFixed(1) + ' %';
  }
  function duration(s) {
    if (s === null || s === undefined) return 'unknown';
    s = Math.round(s);
    if (s < 60) return s + ' s';
    if (s < 3600) return Math.floor(s / 60) + ' min ' + String(s % 60).padStart(2, '0') + ' s';
    return Math.floor(s / 3600) + ' h ' + String(Math.floor((s % 3600) / 60)).padStart(2, '0') + ' min';
  }
  function setText(id, text) { $(id).textContent = text; }
  function cell(tr, text, cls) {
    const td = document.createElement('td');
    td.textContent = text;
    if (cls) td.className = cls;
    tr.appendChild(td);
    return td;
  }
  function fillBody(table, rows, makeRow) {
    const body = table.tBodies[0];
    const fresh = document.createElement('tbody');
    rows.forEach((r) => fresh.appendChild(makeRow(r)));
    table.replaceChild(fresh, body);
  }
  // abs_E_drag -> |E_drag|, P2P2 -> P2P2 (the paper's names).
  function objectiveLabel(name) {
    return name.replace(/^abs_(.*)$/, '|$1|');
  }
  function objectiveUnit(name) {
    return name.startsWith('P2P') ? 'm' : 'J';
  }

  function showProblems(list) {
    const ul = $('problems');
    ul.replaceChildren();
    list.forEach((p) => {
      const li = document.createElement('li');
      li.textContent = p;
      ul.appendChild(li);
    });
    ul.hidden = list.length === 0;
  }

  function renderProgress(doc) {
    const c = doc.cases;
    setText('cases-done', c.done);
    setText('cases-running', c.running);
    setText('cases-failed', c.failed);
    setText('cases-pending', c.pending);
    setText('cases-total', c.total);
    const total = Math.max(1, c.total);
    $('bar-done').style.width = (100 * c.done / total) + '%';
    $('bar-failed').style.width = (100 * c.failed / total) + '%';
    $('bar-running').style.width = (100 * c.running / total) + '%';
    setText('rate', doc.results_per_s === null ? '-' : fmt(doc.results_per_s, 3) + ' results/s');
    setText('eta', doc.complete ? 'done' : duration(doc.eta_s));
    setText('workers-alive', doc.workers_alive === null ? '-' : doc.workers_alive + ' alive, ' + doc.worker_slots + ' solver threads');
    setText('baseline-state', doc.baseline ? doc.baseline.state + (doc.baseline.failure ? ': ' + doc.baseline.failure : '') : '-');
    setText('designs-done', doc.designs_done);
    setText('front-size', doc.front.size + ' designs');
    const state = $('state');
    if (!doc.coordinator.reachable) {
      state.textContent = 'coordinator not answering';
      state.className = 'pill lost';
    } else if (doc.complete) {
      state.textContent = 'complete';
      state.className = 'pill complete';
    } else if (!doc.workers_alive) {
      state.textContent = 'waiting for workers';
      state.className = 'pill waiting';
    } else {
      state.textContent = 'running';
      state.className = 'pill running';
    }
  }

  // One scatter per sensor and energy: P2P_k against |E_drag| and against |E_VIV| (the
  // paper's Figs 6 and 10), each design a dot, the front ringed, the selected design red.
  function buildCharts(doc) {
    live.charts.forEach((c) => c.chart.destroy());
    live.charts = [];
    const holder = $('maps');
    holder.replaceChildren();
    const names = doc.study.objective_names || [];
    for (let k = 2; k < names.length; ++k) {
      for (let e = 0; e < 2; ++e) {
        const box = document.createElement('div');
        box.className = 'map';
        const canvas = document.createElement('canvas');
        canvas.className = 'map-canvas';
        canvas.setAttribute('aria-label', names[k] + ' against ' + names[e]);
        box.appendChild(canvas);
        holder.appendChild(box);
        const chart = new window.Chart(canvas, {
          type: 'scatter',
          data: {
            datasets: [
              { label: 'designs', data: [], pointRadius: 2, pointHoverRadius: 4, backgroundColor: 'rgba(60, 90, 140, 0.45)', borderWidth: 0, order: 4 },
              { label: 'front', data: [], pointRadius: 4, backgroundColor: 'rgba(0,0,0,0)', borderColor: '#111', borderWidth: 1.2, order: 2 },
              { label: 'selected', data: [], pointRadius: 6, pointStyle: 'rectRot', backgroundColor: '#d62728', borderColor: '#7f0000', borderWidth: 1, order: 1 },
              { label: 'baseline', data: [], pointRadius: 7, pointStyle: 'crossRot', borderColor: '#000', borderWidth: 2, order: 3 },
            ],
          },
          options: {
            animation: false,
            parsing: false,
            normalized: true,
            responsive: true,
            maintainAspectRatio: false,
            plugins: {
              legend: { labels: { boxWidth: 10, font: { size: 11 }, sort: (a, b) => a.datasetIndex - b.datasetIndex } },
              tooltip: {
                callbacks: {
                  label: (ctx) => (ctx.raw.id === undefined ? 'baseline' : (doc.study.robust ? 'design ' : 'case ') + ctx.raw.id) +
                    ': (' + fmt(ctx.raw.x) + ', ' + fmt(ctx.raw.y) + ')',
                },
              },
            },
            scales: {
              x: { type: 'linear', title: { display: true, text: objectiveLabel(names[e]) } },
              y: { type: 'linear', title: { display: true, text: names[k] } },
            },
          },
        });
        live.charts.push({ chart, x: e, y: k });
      }
    }
  }

  function renderMap(doc) {
    const map = doc.map;
    const names = doc.study.objective_names || [];
    if (live.charts.length !== 2 * Math.max(0, names.length - 2)) {
      buildCharts(doc);
      live.mapKey = '';
    }
    // Redrawn only when the points changed: six panels of 10,000 points take half a second.
    // A plain study's points only come; a robust study's also move as scenarios come in.
    const scenarios = map.points.reduce((n, p) => n + (p.scenarios || 0), 0);
    const key = [map.points.length, scenarios, map.normalised, doc.front.size, doc.selected ? doc.selected.id : ''].join('|');
    if (key === live.mapKey) return;
    live.mapKey = key;
    const value = (p, i) => {
      const v = map.normalised ? (p.n ? p.n[i] : null) : p.j[i];
      return v === null || v === undefined ? NaN : v;
    };
    setText('map-note', map.normalised
      ? 'Each objective over the baseline\'s (1 = as the baseline; below 1 is better). ' + map.points.length + ' designs.'
      : 'No baseline result yet: raw values (J, m). ' + map.points.length + ' designs.');
    live.charts.forEach(({ chart, x, y }) => {
      const all = map.points.map((p) => ({ x: value(p, x), y: value(p, y), id: p.id }));
      chart.data.datasets[0].data = all;
      chart.data.datasets[1].data = all.filter((_, i) => map.points[i].front);
      chart.data.datasets[2].data = all.filter((_, i) => map.points[i].selected);
      chart.data.datasets[3].data = map.normalised ? [{ x: 1, y: 1 }] : [];
      const axis = (i) => objectiveLabel(names[i]) + (map.normalised ? ' / baseline' : ' (' + objectiveUnit(names[i]) + ')');
      chart.options.scales.x.title.text = axis(x);
      chart.options.scales.y.title.text = axis(y);
      chart.update('none');
    });
  }

  function renderFront(doc) {
    const names = doc.study.objective_names || [];
    const head = $('front').tHead;
    head.replaceChildren();
    const tr = document.createElement('tr');
    const th = (t) => { const h = document.createElement('th'); h.textContent = t; tr.appendChild(h); };
    th(doc.study.robust ? 'design' : 'case');
    names.forEach((n) => th(objectiveLabel(n) + ' ' + objectiveUnit(n)));
    names.forEach((n) => th(objectiveLabel(n) + ' %'));
    th('norm');
    head.appendChild(tr);
    fillBody($('front'), doc.front.rows, (r) => {
      const row = document.createElement('tr');
      if (r.selected) row.className = 'selected';
      cell(row, (r.selected ? '* ' : '') + r.id);
      r.j.forEach((v) => cell(row, fmt(v, 5)));
      r.pct.forEach((v) => cell(row, v === null ? '-' : pct(v)));
      cell(row, fmt(r.norm, 4));
      return row;
    });
    const shown = doc.front.rows.length;
    setText('front-count', doc.front.size + ' designs' + (shown < doc.front.size ? ', the ' + shown + ' of least norm shown' : '') + ', least norm first');
  }

  function renderSelected(doc) {
    const s = doc.selected;
    $('selected').hidden = !s;
    $('selected-none').hidden = !!s;
    if (!s) return;
    let title = (s.kind === 'design' ? 'design ' : 'case ') + s.id;
    if (s.norm !== undefined && s.norm !== null) title += ', norm ' + fmt(s.norm) + ' +- ' + fmt(s.norm_se, 2);
    setText('selected-title', title);
    fillBody($('selected-change'), s.change_against_baseline || [], (c) => {
      const row = document.createElement('tr');
      cell(row, objectiveLabel(c.objective));
      let text = pct(c.pct);
      if (c.low !== undefined && c.low !== null) text += '  [' + pct(c.low) + ', ' + pct(c.high) + ']';
      cell(row, text);
      return row;
    });
    fillBody($('selected-design'), s.design || [], ([name, v]) => {
      const row = document.createElement('tr');
      cell(row, name);
      cell(row, fmt(v, 6));
      return row;
    });
  }

  function renderRace(doc) {
    const r = doc.race;
    $('race-section').hidden = !r;
    if (!r) return;
    const dl = $('race');
    dl.replaceChildren();
    const fact = (k, v) => {
      const d = document.createElement('div');
      const dt = document.createElement('dt');
      dt.textContent = k;
      const dd = document.createElement('dd');
      dd.textContent = v;
      d.append(dt, dd);
      dl.appendChild(d);
    };
    fact('round', r.round);
    fact('designs in the race', r.designs_in_race + ' of ' + r.designs);
    fact('scenarios each', r.scenarios_per_design);
    fact('runs', r.runs_done + ' done of ' + r.runs_planned + ' planned' + (r.budget ? ', budget ' + r.budget : ''));
    fact('p_best', r.decisions > 0 ? fmt(r.p_best, 3) : 'no decision yet');
    fact('resolved', r.resolved ? 'yes' : 'not yet');
    fact('ended', r.ending || 'running');
  }

  function renderWorkers(doc) {
    fillBody($('workers'), doc.workers, (w) => {
      const row = document.createElement('tr');
      cell(row, w.name);
      cell(row, w.running.length ? w.running.join(', ') : '-');
      cell(row, w.results + (w.failures ? ' (' + w.failures + ' failed)' : ''));
      cell(row, w.last_word, 'text');
      cell(row, w.last_heard_s === null ? '-' : duration(w.last_heard_s) + ' ago');
      return row;
    });
  }

  function renderFailures(doc) {
    fillBody($('failures'), doc.failures, (f) => {
      const row = document.createElement('tr');
      cell(row, f.baseline ? 'baseline' : String(f.case_id));
      cell(row, f.kind, 'text');
      cell(row, f.message, 'text');
      cell(row, f.worker || '-');
      return row;
    });
    setText('failures-count', doc.failures_total ? doc.failures_total + ' cases' : 'none');
  }

  function render(doc) {
    live.document = doc;
    document.title = 'vivfarm: ' + (doc.study.name || 'study') + ' ' + doc.cases.done + '/' + doc.cases.total;
    setText('study-name', doc.study.name || 'study');
    showProblems(doc.problems || []);
    renderProgress(doc);
    renderMap(doc);
    renderFront(doc);
    renderSelected(doc);
    renderRace(doc);
    renderWorkers(doc);
    renderFailures(doc);
    setText('updated', 'updated ' + new Date(doc.generated_ms).toLocaleTimeString());
    setText('footer-db', 'study ' + doc.study.db + ';');
    setText('footer-coordinator', 'coordinator ' + doc.coordinator.endpoint);
  }

  async function poll() {
    try {
      const answer = await fetch('status.json', {
        cache: 'no-store',
        headers: token ? { Authorization: 'Bearer ' + token } : {},
      });
      if (answer.status === 401) {
        showProblems(['This study has a token: open the page with ?token=TOKEN in its address.']);
        $('state').textContent = 'token needed';
        $('state').className = 'pill lost';
      } else if (!answer.ok) {
        showProblems(['The server answered ' + answer.status + ': ' + (await answer.text())]);
      } else {
        render(await answer.json());
        live.updates += 1;
      }
    } catch (e) {
      live.failures += 1;
      $('state').textContent = 'coordinator gone';
      $('state').className = 'pill lost';
      showProblems(['No answer from the coordinator (' + e.message + '); it may have finished or stopped.']);
    }
    window.setTimeout(poll, refreshS * 1000);
  }

  poll();
})();
