// Frame time of the workbench page with N synthetic latent points beside the 3D scene
// (the page's bench mode), in headless Chromium: requestAnimationFrame deltas over 6 s
// after the first frame, printed as median, mean, p95 and max.
//
// Usage (puppeteer-core is not a dependency of the project; install it anywhere):
//   npm install --prefix /tmp/pp puppeteer-core@23
//   dammp serve --bootstrap off --addr 127.0.0.1:8731 --data DIR [--web-dir BUNDLE] &
//   NODE_PATH=/tmp/pp/node_modules node scripts/page-frame-bench.js http://127.0.0.1:8731/ 90000
// An older bundle to compare against: `git archive REV assets/web | tar -x -C /tmp/old`
// and `--web-dir /tmp/old/assets/web`.
const puppeteer = require('puppeteer-core');

(async () => {
  const url = process.argv[2];
  const n = Number(process.argv[3] || 90000);
  const browser = await puppeteer.launch({
    executablePath: '/usr/bin/chromium', headless: true,
    args: ['--no-sandbox', '--window-size=1280,720'],
    defaultViewport: {width: 1280, height: 720}, protocolTimeout: 300000,
  });
  const page = await browser.newPage();
  await page.goto(url);
  await page.waitForFunction(() => { try { return window.dammp.ready(); } catch (e) { return false; } }, {timeout: 60000});
  await new Promise((r) => setTimeout(r, 1000));
  const renderer = await page.evaluate(() => document.getElementById('backend').textContent);
  await page.evaluate((n) => {
    window.dammp.bench_mode(n);
    window.__raf = [];
    const f = (t) => { window.__raf.push(t); requestAnimationFrame(f); };
    requestAnimationFrame(f);
  }, n);
  await page.waitForFunction(() => window.__raf.length >= 2, {timeout: 120000});
  await page.evaluate(() => { window.__from = window.__raf.length - 1; });
  await new Promise((r) => setTimeout(r, 6000));
  const s = await page.evaluate(() => {
    const t = window.__raf.slice(window.__from);
    const d = [];
    for (let i = 1; i < t.length; i++) d.push(t[i] - t[i - 1]);
    d.sort((a, b) => a - b);
    const q = (x) => d[Math.round((d.length - 1) * x)];
    return [d.length, d.reduce((a, b) => a + b, 0) / d.length, q(0.5), q(0.95), d[d.length - 1]];
  });
  console.log(`${renderer}, ${n} points: frames ${s[0]}, median ${s[2].toFixed(1)} ms, mean ${s[1].toFixed(1)} ms, p95 ${s[3].toFixed(1)} ms, max ${s[4].toFixed(1)} ms`);
  await browser.close();
})().catch((e) => { console.error(e); process.exit(1); });
