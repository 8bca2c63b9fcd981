// Drives the playground page in headless Chromium (puppeteer-core): loads it, waits for the listing and the
// image, edits the shader and sees the listing, the slot count and the image change, breaks it and sees the
// X3000 marker on the right line, moves an annotation control and sees the image change.
//
//   node browser_test.js --hlslc build/bin/hlslc --chromium /usr/bin/chromium [--screenshot out.png]
'use strict';
const { spawn } = require('child_process');
const puppeteer = require('puppeteer-core');

function arg(name, dflt) {
  const i = process.argv.indexOf(name);
  return i >= 0 ? process.argv[i + 1] : dflt;
}

function startServer(hlslc) {
  return new Promise((resolve, reject) => {
    const proc = spawn(hlslc, ['serve', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
    process.on('exit', () => proc.kill());  // also when the test fails or is interrupted
    let out = '';
    const timer = setTimeout(() => reject(new Error('hlslc serve did not print its URL')), 20000);
    proc.stdout.on('data', (d) => {
      out += d;
      const m = /listening on (http:\/\/\S+)/.exec(out);
      if (m) {
        clearTimeout(timer);
        resolve({ proc, url: m[1] });
      }
    });
    proc.on('exit', (code) => reject(new Error(`hlslc serve exited with ${code}: ${out}`)));
  });
}

let failures = 0;
function check(name, cond, detail) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${name}${cond ? '' : ': ' + JSON.stringify(detail)}`);
  if (!cond) failures++;
}

const snapshot = (page) => page.evaluate(() => ({
  listing: document.getElementById('listing').textContent,
  slots: document.getElementById('slots').dataset.total,
  image: document.getElementById('image').src,
  renderError: document.getElementById('render-error').textContent,
  technique: document.getElementById('technique').value,
  renders: window.playground.state.renders,
  compiles: window.playground.state.compiles,
}));

// Waits until the page has compiled and rendered since `before` (both counters moved) and nothing is pending.
async function settled(page, before, timeout = 20000) {
  await page.waitForFunction((c, r) => {
    const s = window.playground.state;
    return s.compiles > c && s.renders > r;
  }, { timeout, polling: 50 }, before.compiles, before.renders);
  await new Promise((r) => setTimeout(r, 300));  // a render scheduled after the compile
  return snapshot(page);
}

// Pixels that differ between two PNG data URLs (decoded in the page).
function pixelDiff(page, a, b) {
  return page.evaluate(async (x, y) => {
    const load = (src) => new Promise((res, rej) => { const i = new Image(); i.onload = () => res(i); i.onerror = rej; i.src = src; });
    const [ia, ib] = await Promise.all([load(x), load(y)]);
    const data = (img) => {
      const c = document.createElement('canvas');
      c.width = img.width; c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      return g.getImageData(0, 0, img.width, img.height).data;
    };
    const da = data(ia), db = data(ib);
    if (da.length !== db.length) return -1;
    let n = 0;
    for (let i = 0; i < da.length; i += 4) if (da[i] !== db[i] || da[i + 1] !== db[i + 1] || da[i + 2] !== db[i + 2]) n++;
    return n;
  }, a, b);
}

// Replaces the editor's text (as typing would: the value changes, then an input event).
async function setSource(page, text) {
  await page.evaluate((t) => {
    const s = document.getElementById('source');
    s.value = t;
    s.dispatchEvent(new Event('input', { bubbles: true }));
  }, text);
}

async function main() {
  const hlslc = arg('--hlslc');
  const chromium = arg('--chromium', '/usr/bin/chromium');
  const shot = arg('--screenshot');
  const { proc, url } = await startServer(hlslc);
  const browser = await puppeteer.launch({
    executablePath: chromium, headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run'],
  });
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    await page.setViewport({ width: 1400, height: 900 });
    const t0 = Date.now();
    await page.goto(url, { waitUntil: 'load' });
    if (process.env.HLSLC_TRACE) console.log('loaded', Date.now() - t0);

    // 1. The page compiles and renders its example.
    await page.waitForFunction(() => document.getElementById('listing').textContent.includes('ps_2_0') &&
      document.getElementById('image').src.startsWith('data:image/png'), { timeout: 20000, polling: 50 });
    await new Promise((r) => setTimeout(r, 300));
    const first = await snapshot(page);
    check('listing shown', first.listing.includes('ps_2_0') && /\bdp3/.test(first.listing), first.listing.slice(0, 200));
    check('slot count shown', +first.slots > 0, first.slots);
    const highlighted = await page.evaluate(() => ({
      kw: document.querySelectorAll('#highlight .tok-kw').length, type: document.querySelectorAll('#highlight .tok-type').length,
      fn: document.querySelectorAll('#highlight .tok-fn').length, sem: document.querySelectorAll('#highlight .tok-sem').length,
      com: document.querySelectorAll('#highlight .tok-com').length, num: document.querySelectorAll('#highlight .tok-num').length,
    }));
    check('syntax highlighting', Object.values(highlighted).every((n) => n > 0), highlighted);
    await page.waitForFunction(() => document.querySelectorAll('#fit table tr').length > 3, { timeout: 20000, polling: 100 });
    const fitText = await page.$eval('#fit', (e) => e.textContent);
    check('fit table shown', fitText.includes('ps_2_0') && fitText.includes('lowest: ps_2_0'), fitText.slice(0, 300));

    // 2. An edit: one more line in the pixel shader changes the listing, the slot count and the image.
    const source = await page.$eval('#source', (e) => e.value);
    const edited = source.replace('    return AmbientColor + DiffuseColor * diff + spec;',
      '    spec = spec * spec * 4;\n    return AmbientColor + DiffuseColor * diff * float4(0.2, 1, 0.4, 1) + spec;');
    check('the example has the line the test edits', edited !== source, '');
    await setSource(page, edited);
    const second = await settled(page, first);
    check('listing changed', second.listing !== first.listing && second.listing.includes('ps_2_0'), '');
    check('slot count changed', +second.slots > +first.slots, [first.slots, second.slots]);
    const d1 = await pixelDiff(page, first.image, second.image);
    check('image changed', second.image !== first.image && d1 > 100, [d1, second.renderError]);

    // 3. A broken edit: the semicolon after `float3 N = normalize(Norm)` removed; the error is at the next token.
    const broken = edited.replace('float3 N = normalize(Norm);', 'float3 N = normalize(Norm)');
    const lines = broken.split('\n');
    const errLine = lines.findIndex((l) => l.includes('float3 N = normalize(Norm)')) + 2;
    await setSource(page, broken);
    await page.waitForSelector(`#gutter .ln.error[data-line="${errLine}"]`, { timeout: 20000 });
    const marker = await page.$eval(`#gutter .ln.error[data-line="${errLine}"]`, (e) => ({ code: e.dataset.code, title: e.title }));
    check('X3000 marker on the right line', marker.code.includes('X3000') && marker.title.includes(`playground.fx(${errLine},`), marker);
    const lineMarked = await page.$eval(`#highlight .line[data-line="${errLine}"]`, (e) => e.classList.contains('error'));
    check('the source line is marked', lineMarked, '');
    const listItem = await page.$eval('#diagnostics li.error', (e) => e.textContent);
    check('diagnostic listed', listItem.includes('X3000'), listItem);
    if (shot) {
      await page.screenshot({ path: shot.replace(/\.png$/, '.error.png') });
    }

    // 4. Fixed again: the marker goes.
    const before = await snapshot(page);
    await setSource(page, edited);
    await settled(page, before);
    const markers = await page.$$eval('#gutter .ln.error', (e) => e.length);
    check('marker gone after the fix', markers === 0, markers);

    // 5. An annotation control (UIWidget = "slider", UIMin/UIMax) changes the render.
    const slider = await page.$('#controls input[type=range][data-param="SpecularPower"]');
    check('slider control from the annotations', slider !== null, '');
    const label = await page.$eval('#controls', (e) => e.textContent);
    check('control labels from UIName', label.includes('Shininess') && label.includes('Diffuse colour'), label);
    const colour = await page.$('#controls input[type=color][data-param="DiffuseColor"]');
    check('colour control', colour !== null, '');
    const third = await snapshot(page);
    await page.$eval('#controls input[type=range][data-param="SpecularPower"]', (e) => {
      e.value = e.min;
      e.dispatchEvent(new Event('input', { bubbles: true }));
    });
    await page.waitForFunction((r) => window.playground.state.renders > r, { timeout: 20000, polling: 50 }, third.renders);
    const fourth = await snapshot(page);
    const d2 = await pixelDiff(page, third.image, fourth.image);
    check('the slider changes the image', d2 > 100, [d2, fourth.renderError, fourth.technique]);

    // 6. The precision switch reaches the render.
    await page.select('#precision', 'fp16');
    await page.waitForFunction(() => document.getElementById('render-info').textContent.includes('fp16'), { timeout: 20000, polling: 50 });
    check('precision switch', true, '');
    await page.select('#precision', 'fp32');
    await page.waitForFunction(() => document.getElementById('render-info').textContent.includes('fp32'), { timeout: 20000, polling: 50 });

    // 7. The trade panel: the plot and the table of the technique at four precision models.
    await page.click('#trade-run');
    await page.waitForFunction(() => { const t = document.getElementById('trade').textContent; return t && t !== 'running...'; },
      { timeout: 60000, polling: 100 });
    const trade = await page.$eval('#trade', (e) => ({ text: e.textContent, plot: !!e.querySelector('img'), table: e.querySelector('pre') ? e.querySelector('pre').textContent : '' }));
    check('trade panel shows the plot and table', trade.plot && trade.table.includes('Phong/fp16') && trade.table.includes('psnr_db'), trade);
    if (shot) {
      const panel = await page.$('#trade-panel');
      await panel.screenshot({ path: shot.replace(/\.png$/, '.trade.png') });
    }

    check('no script errors', errors.length === 0, errors);
    check('the example renders its technique', first.technique === 'Phong', first.technique);
    if (shot) {
      await page.reload({ waitUntil: 'load' });
      await page.waitForFunction(() => document.getElementById('image').src.startsWith('data:image/png'), { timeout: 20000 });
      await page.waitForFunction(() => document.querySelectorAll('#fit table tr').length > 3, { timeout: 20000 });
      await new Promise((r) => setTimeout(r, 800));
      await page.screenshot({ path: shot });
      console.log(`screenshot: ${shot}`);
    }
  } finally {
    await browser.close();
    proc.kill();
  }
  if (failures) {
    console.log(`${failures} failure(s)`);
    process.exit(1);
  }
  console.log('serve browser: all checks passed');
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
