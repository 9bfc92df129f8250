// ctest StudioBrowser: Debian's chromium, driven headless by puppeteer-core (web/, npm; no
// browser is downloaded), opens `voussoir studio`, sees the demo's preview, changes the scale
// and sees the preview change, runs the demo, waits for it to finish, sees it coloured by
// template and by error in the studio's view, opens its report; no console errors anywhere.
// Exit 77 (skipped) without chromium or puppeteer-core.
//
//   node tests/web/studio_browser_test.mjs VOUSSOIR_BINARY
import {spawn} from 'node:child_process';
import {existsSync, mkdtempSync, rmSync} from 'node:fs';
import {createRequire} from 'node:module';
import {tmpdir} from 'node:os';
import path from 'node:path';
import {fileURLToPath} from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const web = path.join(here, '..', '..', 'web');
const chromium = '/usr/bin/chromium';
let puppeteer;
try {
  puppeteer = createRequire(path.join(web, 'package.json'))('puppeteer-core');
} catch {
  console.log('SKIP: puppeteer-core is not installed (scripts/setup runs npm ci in web/)');
  process.exit(77);
}
if (!existsSync(chromium)) {
  console.log('SKIP: chromium not found (scripts/setup installs Debian\'s chromium)');
  process.exit(77);
}

function startStudio(binary, workdir) {
  const child = spawn(binary, ['studio', '--port', '0', '--workdir', workdir],
                      {stdio: ['ignore', 'pipe', 'inherit']});
  return new Promise((resolve, reject) => {
    child.stdout.once('data', (data) => {
      const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(String(data));
      if (m) resolve({child, url: m[0]}); else reject(new Error(`studio said: ${data}`));
    });
    child.once('exit', (code) => reject(new Error(`the studio exited (${code})`)));
  });
}

function check(condition, message) {
  if (!condition) throw new Error(message);
}

// The studio's view coloured `by`: how many of its pixels are coloured (saturated: not the
// white background, the grey preview or dark edges) and how many of those have the hue of
// one of the colours the run's view data gives for that colouring (within 12°; the lights are
// white and grey, so they change lightness, not hue), and the hues seen (30° bins).
async function viewHues(page, id, by) {
  await page.waitForFunction((b) => document.body.dataset.colouring === b, {timeout: 10000}, by);
  await new Promise((r) => setTimeout(r, 300));  // a few frames
  return page.evaluate(async (runId, colouring) => {
    const hue = (r, g, b) => {
      const max = Math.max(r, g, b), min = Math.min(r, g, b), d = max - min;
      if (max === 0 || d / max < 0.25 || max < 40) return null;
      const h = max === r ? (g - b) / d : max === g ? 2 + (b - r) / d : 4 + (r - g) / d;
      return (60 * h + 360) % 360;
    };
    const data = await (await fetch(`/api/runs/${runId}/view`)).json();
    const wanted = [...new Set(data.elements.map((e) => e[`${colouring}_colour`]))].map((c) =>
      hue(parseInt(c.slice(1, 3), 16), parseInt(c.slice(3, 5), 16), parseInt(c.slice(5, 7), 16)));
    const canvas = document.querySelector('#view3d canvas');
    const copy = document.createElement('canvas');
    copy.width = canvas.width; copy.height = canvas.height;
    const c = copy.getContext('2d');
    c.drawImage(canvas, 0, 0);
    const px = c.getImageData(0, 0, copy.width, copy.height).data;
    let shell = 0, matching = 0;
    const bins = new Set();
    for (let i = 0; i < px.length; i += 4) {
      const h = hue(px[i], px[i + 1], px[i + 2]);
      if (h === null) continue;
      ++shell;
      bins.add(Math.floor(h / 30));
      if (wanted.some((w) => w !== null && Math.min(Math.abs(h - w), 360 - Math.abs(h - w)) < 12)) ++matching;
    }
    return {shell, matching, hues: [...bins].sort((a, b) => a - b)};
  }, id, by);
}

async function main() {
  const tmp = mkdtempSync(path.join(tmpdir(), 'studio-browser-'));
  const {child, url} = await startStudio(process.argv[2], path.join(tmp, 'studio'));
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true, userDataDir: path.join(tmp, 'profile'),
    args: ['--no-sandbox', '--use-gl=swiftshader', '--enable-unsafe-swiftshader', '--window-size=1200,800']});
  const errors = [];
  // Chromium's software GL reports its own performance notes on the console; they are not the
  // page's.
  const driverNote = (text) => text.includes('GL Driver Message');
  // Console errors and warnings, uncaught errors and failed requests of a page.
  const watch = (page) => {
    page.on('console', (m) => {
      if ((m.type() === 'error' || m.type() === 'warn') && !driverNote(m.text())) errors.push(m.text());
    });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('response', (r) => { if (r.status() >= 400) errors.push(`HTTP ${r.status()} for ${r.url()}`); });
  };
  try {
    const page = await browser.newPage();
    await page.setViewport({width: 1200, height: 800});
    watch(page);
    await page.goto(url);
    await page.waitForFunction(() => Number(document.body.dataset.previews) >= 1, {timeout: 30000});
    const kept = await page.evaluate(() => Number(document.body.dataset.kept));
    check(kept === 188, `the demo's preview keeps ${kept} polygons, expected 188`);
    // A larger scale: fewer, larger tiles.
    await page.evaluate(() => {
      const s = document.getElementById('scale');
      s.value = String(Math.log10(2));
      s.dispatchEvent(new Event('input'));
    });
    await page.waitForFunction((k) => Number(document.body.dataset.kept) !== k, {timeout: 30000}, kept);
    const larger = await page.evaluate(() => Number(document.body.dataset.kept));
    check(larger > 0 && larger < kept, `at scale 2 the preview keeps ${larger}`);
    // Back to the demo's scale, and run it with K_E = K_D = 1.
    await page.evaluate(() => {
      const s = document.getElementById('scale');
      s.value = String(Math.log10(1.2));
      s.dispatchEvent(new Event('input'));
      document.getElementById('ke').value = '1';
      document.getElementById('kd').value = '1';
    });
    await page.waitForFunction((k) => Number(document.body.dataset.kept) === k, {timeout: 30000}, kept);
    await page.click('#run');
    await page.waitForFunction(() => document.body.dataset.runStatus, {timeout: 300000});
    const status = await page.evaluate(() => document.body.dataset.runStatus);
    check(status === 'done', `the run ended ${status}: ${await page.$eval('#log', (l) => l.textContent)}`);
    const id = await page.evaluate(() => document.body.dataset.run);
    await page.waitForSelector(`a[href="/runs/${id}/report.html"]`, {timeout: 30000});
    // The finished run in the studio's own 3-D view: coloured by template, then by error, each
    // pixel of the shell in a colour that the run's view data gives its elements.
    await page.waitForFunction((i) => document.body.dataset.shown === i, {timeout: 30000}, id);
    const byTemplate = await viewHues(page, id, 'template');
    await page.click('#view-mode input[value=error]');
    const byError = await viewHues(page, id, 'error');
    for (const [name, v] of [['template', byTemplate], ['error', byError]])
      check(v.shell > 2000 && v.matching / v.shell > 0.97,
            `coloured by ${name}: ${v.matching} of ${v.shell} coloured pixels in its colours`);
    check(byTemplate.hues.join() !== byError.hues.join(),
          `the colourings look the same: ${byTemplate.hues} and ${byError.hues}`);
    // The run's report: its viewer finishes and colours M' by template.
    const report = await browser.newPage();
    watch(report);
    await report.goto(`${url}runs/${id}/report.html`);
    await report.waitForFunction(() => document.body.dataset.ready === 'yes', {timeout: 60000});
    check(await report.evaluate(() => document.body.dataset.errors) === '0', 'errors in the report');
    console.log(`preview ${kept} -> ${larger} polygons; run ${id} ${status}; view coloured by ` +
                `template (${byTemplate.matching}/${byTemplate.shell} px) and error ` +
                `(${byError.matching}/${byError.shell} px); report ready`);
  } finally {
    await browser.close();
    child.kill('SIGTERM');
    rmSync(tmp, {recursive: true, force: true});
  }
  check(errors.length === 0, `console errors: ${errors.join(' | ')}`);
  console.log('studio in the browser: all checks passed');
}

main().catch((e) => { console.error(String(e.stack || e)); process.exit(1); });
