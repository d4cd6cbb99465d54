#!/usr/bin/env node
// Loads one page in Debian's headless Chromium and prints what it saw as one JSON object
// (README.md beside this file): console and page errors, element counts, expression values,
// and whether a screenshot is blank. Exit codes: 0 the page loaded without errors; 1 it logged
// a console error, threw, or an --eval threw; 2 bad arguments; 3 the page did not load, or
// --wait-for did not hold within --timeout, or the browser could not start.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import zlib from 'node:zlib';

const USAGE =
  'usage: node check_page.mjs URL [--count CSS_SELECTOR]... [--eval JS_EXPR]... ' +
  '[--screenshot FILE] [--wait-for JS_EXPR] [--timeout S]';

// A screenshot is blank unless the pixels that differ from its most common colour make up at
// least this fraction of it: one line of text on a 1280x800 page is about 0.5 %, a chart
// or a table several per cent, a cursor or an anti-aliased border far less.
const NONBLANK_FRACTION = 0.01;
// How often --wait-for looks again.
const WAIT_POLL_MS = 100;

// The flags Chromium runs with here: no GPU, no network of its own (updates, sync, QUIC),
// and a profile of its own that is removed afterwards.
const CHROMIUM_FLAGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

function parseArgs(argv) {
  const a = { url: null, counts: [], evals: [], screenshot: null, waitFor: null, timeoutS: 30 };
  for (let i = 0; i < argv.length; ++i) {
    const flag = argv[i];
    const value = () => {
      if (i + 1 >= argv.length) throw new Error(`${flag} needs a value`);
      return argv[++i];
    };
    if (flag === '--count') a.counts.push(value());
    else if (flag === '--eval') a.evals.push(value());
    else if (flag === '--screenshot') a.screenshot = value();
    else if (flag === '--wait-for') a.waitFor = value();
    else if (flag === '--timeout') {
      const text = value();
      a.timeoutS = Number(text);
      if (!(a.timeoutS > 0) || !Number.isFinite(a.timeoutS))
        throw new Error(`--timeout takes a number of seconds > 0, got '${text}'`);
    } else if (flag === '--help' || flag === '-h') {
      process.stdout.write(USAGE + '\n');
      process.exit(0);
    } else if (flag.startsWith('--')) throw new Error(`unknown option ${flag}`);
    else if (a.url === null) a.url = flag;
    else throw new Error(`one URL only; got '${a.url}' and '${flag}'`);
  }
  if (a.url === null) throw new Error('no URL given');
  return a;
}

// The RGBA pixels of an 8-bit PNG (colour types 0, 2, 4, 6; not interlaced): what Chromium
// writes for a screenshot.
function decodePng(buffer) {
  const signature = Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  if (!buffer.subarray(0, 8).equals(signature)) throw new Error('not a PNG file');
  let width = 0, height = 0, depth = 0, colour = 0, interlace = 0;
  const idat = [];
  for (let at = 8; at < buffer.length;) {
    const length = buffer.readUInt32BE(at);
    const type = buffer.toString('latin1', at + 4, at + 8);
    const data = buffer.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0);
      height = data.readUInt32BE(4);
      depth = data[8];
      colour = data[9];
      interlace = data[12];
    } else if (type === 'IDAT') idat.push(data);
    else if (type === 'IEND') break;
    at += 12 + length;
  }
  const channels = { 0: 1, 2: 3, 4: 2, 6: 4 }[colour];
  if (depth !== 8 || channels === undefined || interlace !== 0)
    throw new Error(`PNG of bit depth ${depth}, colour type ${colour}, interlace ${interlace}: not read here`);
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const pixels = Buffer.alloc(width * height * channels);
  for (let y = 0; y < height; ++y) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const out = y * stride;
    for (let x = 0; x < stride; ++x) {
      const left = x >= channels ? pixels[out + x - channels] : 0;
      const up = y > 0 ? pixels[out - stride + x] : 0;
      const upLeft = y > 0 && x >= channels ? pixels[out - stride + x - channels] : 0;
      let predicted = 0;
      if (filter === 1) predicted = left;
      else if (filter === 2) predicted = up;
      else if (filter === 3) predicted = (left + up) >> 1;
      else if (filter === 4) {
        const p = left + up - upLeft;
        const pa = Math.abs(p - left), pb = Math.abs(p - up), pc = Math.abs(p - upLeft);
        predicted = pa <= pb && pa <= pc ? left : pb <= pc ? up : upLeft;
      } else if (filter !== 0) throw new Error(`PNG row ${y}: unknown filter ${filter}`);
      pixels[out + x] = (line[x] + predicted) & 0xff;
    }
  }
  return { width, height, channels, pixels };
}

// How many distinct colours the picture has, and what fraction of its pixels differ from the
// most common one.
function colourSpread(png) {
  const { width, height, channels, pixels } = png;
  const tally = new Map();
  for (let i = 0; i < width * height; ++i) {
    let key = 0;
    for (let c = 0; c < channels; ++c) key = key * 256 + pixels[i * channels + c];
    tally.set(key, (tally.get(key) || 0) + 1);
  }
  let most = 0;
  for (const n of tally.values()) most = Math.max(most, n);
  const total = width * height;
  return { colours: tally.size, other_fraction: total > 0 ? (total - most) / total : 0 };
}

// Polls the expression from outside the page (page.evaluate, as --eval does), so that the
// page's own Content-Security-Policy, which may forbid eval, stays in force.
async function waitFor(page, expr, timeoutMs) {
  const deadline = Date.now() + timeoutMs;
  let last = 'never evaluated';
  for (;;) {
    try {
      if (await page.evaluate(expr)) return;
      last = 'false';
    } catch (e) {
      last = e.message.split('\n')[0];
    }
    if (Date.now() >= deadline) throw new Error(`--wait-for '${expr}' did not hold within ${timeoutMs / 1000} s (last: ${last})`);
    await new Promise((resolve) => setTimeout(resolve, WAIT_POLL_MS));
  }
}

function jsonValue(v) {
  return v === undefined ? null : v;
}

async function main() {
  let args;
  try {
    args = parseArgs(process.argv.slice(2));
  } catch (e) {
    process.stderr.write(`check_page: ${e.message}\n${USAGE}\n`);
    return 2;
  }
  const report = {
    url: args.url,
    console_errors: [],
    page_errors: [],
    counts: {},
    evals: {},
    eval_errors: {},
    screenshot: args.screenshot,
    screenshot_nonblank: null,
    screenshot_colours: null,
    screenshot_other_fraction: null,
    error: null,
  };
  const timeoutMs = args.timeoutS * 1000;
  const executable = process.env.CHROMIUM || '/usr/bin/chromium';
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'check-page-profile-'));
  let context = null;
  let code = 0;
  try {
    try {
      context = await chromium.launchPersistentContext(profile, {
        executablePath: executable,
        headless: true,
        args: CHROMIUM_FLAGS,
        viewport: { width: 1280, height: 900 },
        timeout: timeoutMs,
      });
    } catch (e) {
      report.error = `cannot start ${executable}: ${e.message.split('\n')[0]}`;
      return 3;
    }
    const page = context.pages()[0] || (await context.newPage());
    page.on('console', (msg) => {
      if (msg.type() === 'error') {
        const where = msg.location();
        report.console_errors.push(
          where && where.url ? `${msg.text()} (${where.url}:${where.lineNumber})` : msg.text());
      }
    });
    page.on('pageerror', (e) => report.page_errors.push(e.stack || e.message || String(e)));
    try {
      await page.goto(args.url, { waitUntil: 'load', timeout: timeoutMs });
      if (args.waitFor !== null) await waitFor(page, args.waitFor, timeoutMs);
    } catch (e) {
      report.error = e.message.split('\n')[0];
      code = 3;
    }
    if (code === 0) {
      for (const selector of args.counts) report.counts[selector] = await page.locator(selector).count();
      for (const expr of args.evals) {
        try {
          report.evals[expr] = jsonValue(await page.evaluate(expr));
        } catch (e) {
          report.eval_errors[expr] = e.message.split('\n')[0];
        }
      }
      if (args.screenshot !== null) {
        const png = await page.screenshot({ path: args.screenshot, fullPage: true });
        const spread = colourSpread(decodePng(png));
        report.screenshot_colours = spread.colours;
        report.screenshot_other_fraction = spread.other_fraction;
        report.screenshot_nonblank = spread.colours > 1 && spread.other_fraction >= NONBLANK_FRACTION;
      }
      if (report.console_errors.length || report.page_errors.length || Object.keys(report.eval_errors).length)
        code = 1;
    }
    return code;
  } finally {
    if (context !== null) await context.close().catch(() => {});
    fs.rmSync(profile, { recursive: true, force: true });
    process.stdout.write(JSON.stringify(report, null, 2) + '\n');
  }
}

process.exitCode = await main();
