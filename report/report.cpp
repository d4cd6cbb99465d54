#include "report/report.hpp"

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "report/case_rerun.hpp"
#include "report/figures.hpp"
#include "report/html_page.hpp"
#include "report/report_json.hpp"
#include "report/svg_to_png.hpp"
#include "report/wavelet_spectra.hpp"
#include "storage/study_db.hpp"
#include "study/case_deck.hpp"
#include "study/spec_reader.hpp"

namespace vivfarm::report {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Status write_text(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) return Error{"cannot write " + tmp.string() + " (disk full, or no permission?)"};
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return Error{"cannot move " + tmp.string() + " to " + path.string() + ": " + ec.message()};
  return ok_status();
}

// A case to run again, and what became of it.
struct Job {
  std::string role, label;
  const study::CaseDef* c = nullptr;
  std::optional<storage::CaseResult> stored;
  std::atomic<double> t{0};
  std::optional<Expected<CaseRerun>> outcome;
  double wall_s = 0;
};

// Runs the jobs, one thread each (at most two: the baseline and the selected design, on
// a two-core machine), reporting progress from this thread.
void run_jobs(const study::StudyDefinition& def, std::vector<std::unique_ptr<Job>>& jobs,
              const std::function<void(const RerunProgress&)>& progress) {
  std::vector<std::thread> threads;
  std::atomic<int> running{static_cast<int>(jobs.size())};
  for (auto& job : jobs) {
    Job* j = job.get();
    threads.emplace_back([&def, j, &running] {
      const Clock::time_point start = Clock::now();
      j->outcome = rerun_case(def, *j->c, j->stored, [j](double t) {
        j->t.store(t, std::memory_order_relaxed);
        return true;
      });
      j->wall_s = seconds_since(start);
      running.fetch_sub(1);
    });
  }
  RerunProgress p;
  for (const auto& job : jobs) {
    p.labels.push_back(job->label);
    p.t.push_back(0);
    p.t_end.push_back(def.settings.t_end);
  }
  auto report_now = [&] {
    for (std::size_t k = 0; k < jobs.size(); ++k) p.t[k] = jobs[k]->t.load(std::memory_order_relaxed);
    if (progress) progress(p);
  };
  while (running.load() > 0) {
    report_now();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : threads) t.join();
  for (std::size_t k = 0; k < jobs.size(); ++k)
    if (jobs[k]->outcome && *jobs[k]->outcome) jobs[k]->t = def.settings.t_end;
  report_now();
}

RerunEntry entry_of(const Job& job) {
  RerunEntry e;
  e.role = job.role;
  e.case_id = job.c->id;
  e.scenario = job.c->scenario;
  e.has_stored = job.stored.has_value();
  e.wall_s = job.wall_s;
  if (!job.outcome || !*job.outcome) {
    e.status = "error";
    e.error = job.outcome ? job.outcome->error().message : "not run";
    return e;
  }
  const CaseRerun& r = **job.outcome;
  e.status = run::to_string(r.result.status);
  e.steps = r.result.steps;
  e.dt = r.result.dt;
  e.matches_stored = r.matches_stored;
  e.e_viv = r.result.E_VIV;
  e.e_drag = r.result.E_drag;
  e.p2p = r.result.P2P;
  return e;
}

std::string paper(const char* figures) { return std::string("As the paper's ") + figures + ". "; }

}  // namespace

std::vector<std::string> report_file_names() {
  std::vector<std::string> names{"report.html", "report.json", "report.html.tmp", "report.json.tmp"};
  for (const char* id :
       {"performance_map", "energy_cumulative", "sensor_displacement", "bnes_displacement", "viv_power",
        "spectra_sensors", "spectra_bnes", "spectra_power", "rank_correlation", "race"})
    for (const char* ext : {".svg", ".png", ".svg.tmp"}) names.push_back(std::string(id) + ext);
  return names;
}

Expected<ReportFiles> write_report(const ReportOptions& options) {
  const Clock::time_point start = Clock::now();
  auto db = storage::StudyDb::open_read_only(options.db.string());
  if (!db) return db.error();
  auto snapshot = db->load_snapshot();
  if (!snapshot) return snapshot.error();
  study::StudyDefinition& def = snapshot->definition;
  auto digest = digest_study(*snapshot);
  if (!digest) return digest.error();

  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (ec) return Error{"cannot make the report folder " + options.out_dir.string() + ": " + ec.message()};

  ReportContent content;
  content.db_path = options.db.string();
  content.definition = &def;
  content.digest = &*digest;
  content.missing = digest->missing;

  // The runs to repeat: the selected design's, and the baseline's under the same current.
  std::map<std::int64_t, const storage::CaseRecord*> record_of;
  for (const auto& c : snapshot->cases) record_of[c.definition.id] = &c;
  std::map<std::int64_t, const storage::CaseResult*> result_of;
  for (const auto& r : snapshot->results) result_of[r.case_id] = &r;
  const DesignPoint* selected = digest->selected ? digest->design(*digest->selected) : nullptr;
  const std::int64_t baseline_case =
      selected ? digest->baseline_case_for(*selected)
               : (digest->baseline_cases.empty() ? 0 : digest->baseline_cases.begin()->second);
  std::vector<std::unique_ptr<Job>> jobs;
  auto add_job = [&](const std::string& role, const std::string& label, std::int64_t case_id) {
    if (!record_of.count(case_id)) return;
    auto job = std::make_unique<Job>();
    job->role = role;
    job->label = label;
    job->c = &record_of.at(case_id)->definition;
    if (result_of.count(case_id)) job->stored = *result_of.at(case_id);
    jobs.push_back(std::move(job));
  };
  add_job("baseline", "baseline (case " + std::to_string(baseline_case) + ")", baseline_case);
  if (selected) {
    content.selected_case = selected->case_id;
    add_job("selected",
            "selected design " + std::to_string(selected->design_id) + " (case " +
                std::to_string(selected->case_id) + ")",
            selected->case_id);
  }
  const Clock::time_point runs_start = Clock::now();
  run_jobs(def, jobs, options.progress);
  ReportFiles files;
  files.rerun_wall_s = seconds_since(runs_start);

  ComparedRuns runs;
  for (const auto& job : jobs) {
    content.reruns.push_back(entry_of(*job));
    const RerunEntry& e = content.reruns.back();
    if (e.status == "error") {
      content.missing.push_back("the " + e.role + " run (case " + std::to_string(e.case_id) +
                                ") could not run again: " + e.error);
      continue;
    }
    if (e.status != "ok")
      content.missing.push_back("the " + e.role + " run (case " + std::to_string(e.case_id) + ") " +
                                e.status + " when run again; its series are drawn up to where it stopped");
    else if (e.has_stored && !e.matches_stored)
      content.missing.push_back("the " + e.role + " run (case " + std::to_string(e.case_id) +
                                ") run again does not give its recorded result bit for bit (another build or "
                                "machine?): its series are this build's");
    const RunSeries* series = &(*job->outcome)->series;
    if (job->role == "baseline") {
      runs.baseline = series;
      runs.baseline_label = "baseline (case " + std::to_string(e.case_id) + ")";
    } else {
      runs.selected = series;
      runs.selected_label = "selected (design " + std::to_string(selected->design_id) + ")";
    }
  }

  // The selected design's BNES, from the deck it runs.
  if (selected) {
    auto spec = study::parse_study_spec(def.spec_text, def.spec_name);
    const std::optional<std::vector<int>> points = spec ? spec->bnes_points : std::nullopt;
    auto deck = study::case_deck(def, record_of.at(selected->case_id)->definition);
    auto table =
        deck ? bnes_table(*deck, points, def.deck_name) : Expected<std::vector<BnesRow>>(deck.error());
    if (table)
      content.bnes = std::move(*table);
    else
      content.bnes_note = "the selected design's BNES cannot be read from its deck: " + table.error().message;
  } else {
    content.bnes_note = "no design is selected yet";
  }

  // The figures, in the page's order.
  const bool maps_robust = digest->robust;
  auto add = [&](Figure f, std::string section, std::string caption) {
    FigureEntry e;
    e.svg = figure_svg(f);
    e.figure = std::move(f);
    e.section = std::move(section);
    e.caption = std::move(caption);
    e.svg_file = e.figure.id + ".svg";
    e.png_file = e.figure.id + ".png";
    content.figures.push_back(std::move(e));
  };
  add(performance_map_figure(*digest), "Performance maps",
      paper("Figs. 6, 10 and A.1") +
          "P2P transverse displacement at each sensor against the cumulative drag energy |E_drag| (top row) "
          "and "
          "the VIV energy input |E_VIV| (bottom row), each over the baseline's: every design with a result "
          "is a "
          "grey dot, the Pareto front's designs are blue, the selected design (least norm of J over the "
          "baseline's) is red, the baseline the cross at (1, 1)." +
          (maps_robust ? std::string(" A design's point is its aggregate over its scenarios; the bars on the "
                                     "front's designs are the intervals of their change against the baseline "
                                     "(paired over the same scenarios) at the study's confidence.")
                       : std::string()));
  add(energy_figure(runs), "Cumulative energies",
      paper("Figs. 7 and 11") +
          "E_VIV(t) and E_drag(t) of the baseline and the selected design, each over the baseline's value at "
          "t_end; the legend gives the selected design's change of |E| at t_end.");
  add(sensor_displacement_figure(runs), "Cross-flow displacement at the sensors",
      paper("Fig. 8a") + "The y displacement of the cable node nearest each sensor's depth.");
  add(bnes_displacement_figure(runs, content.bnes), "BNES masses against the cable",
      paper("Fig. 9a-c") +
          "Each BNES mass's displacement x = s - s0 along its slider, against the rod it rides on (the cable "
          "at its attachment), top device first; runs of large |x| are cross-well motion.");
  add(viv_power_figure(runs), "VIV power input",
      paper("Fig. 12a") +
          "The instantaneous VIV power input to the cable, the sum over cable nodes of F_VIV,y v_y.");
  WaveletSpectra spectra = wavelet_spectra_figures(runs, content.bnes);
  content.spectra_note = spectra.note;
  const std::string how =
      " Morlet wavelet (cmor1.5-1.0, as `vivfarm wavelet`), colour the amplitude |W| from 0 (dark) to the "
      "largest outside the cone of influence (yellow), inside the cone paler; frequency on a log scale.";
  for (auto& f : spectra.figures) {
    std::string caption;
    if (f.id == "spectra_sensors")
      caption = paper("Figs. 8b-c") +
                "The y displacement at each sensor, the baseline left and the selected "
                "design right, on one colour scale per sensor." +
                how;
    else if (f.id == "spectra_bnes")
      caption = paper("Figs. 9d-f") +
                "Each BNES mass's displacement against the cable, the selected design, on "
                "one colour scale for all the devices." +
                how;
    else
      caption = paper("Figs. 12b-c") +
                "The VIV power input, the baseline left and the selected design right, "
                "on one colour scale." +
                how;
    add(std::move(f), "Wavelet spectra", caption);
  }
  add(rank_correlation_figure(*digest), "Design variables and objectives",
      "Not in the paper. Spearman's rank correlation of each design variable with each objective over the "
      "designs with results: +1 when the objective always grows with the variable, -1 when it always falls, "
      "near 0 when the variable alone does not move it monotonically.");
  if (digest->robust)
    add(race_figure(*digest), "The race",
        "Not in the paper. At each round's end the race selects the design of least norm ||J / J_baseline|| "
        "(the baseline itself is at sqrt(" +
            std::to_string(def.objective_names.size()) +
            ")); the bar is its interval at the study's confidence (Student t on the jackknife over scenario "
            "blocks), drawn against the cases run by then.");

  for (const FigureEntry& e : content.figures) {
    const fs::path svg = options.out_dir / e.svg_file, png = options.out_dir / e.png_file;
    if (auto w = write_text(svg, e.svg); !w) return w.error();
    if (auto w = write_png_from_svg(e.svg, png, options.png_scale); !w) return w.error();
    files.figures.push_back(svg);
    files.figures.push_back(png);
  }
  files.html = options.out_dir / "report.html";
  files.json = options.out_dir / "report.json";
  files.missing = content.missing;
  if (auto w = write_text(files.html, html_page(content)); !w) return w.error();
  if (auto w = write_text(files.json, report_json(content)); !w) return w.error();
  files.wall_s = seconds_since(start);
  return files;
}

}  // namespace vivfarm::report
