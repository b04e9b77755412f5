// The browser viewer in real headless Chromium (Debian `chromium`, driven by npm
// `playwright-core`): start the real server, load the page, connect, play a moving sign, and
// check that two screenshots at different times show the avatar and differ.
//
// Run: node --test tests/browser/viewer.test.mjs   (from the repository root)
// Serves the built-in CC0 default avatar (avatars/default); needs the signcast
// binary (SIGNCAST_BIN, default target/debug/signcast), /usr/bin/chromium (CHROMIUM to
// override), and `npm install` in tests/node. Screenshots go to SIGNCAST_SCREENSHOTS or a
// temporary folder.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { createServer, request } from 'node:http';
import { existsSync, mkdtempSync, readFileSync, mkdirSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, dirname, extname, resolve, normalize } from 'node:path';
import { fileURLToPath } from 'node:url';

const repo = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
const require = createRequire(join(repo, 'tests/node/package.json'));
const bin = process.env.SIGNCAST_BIN || join(repo, 'target/debug/signcast');
const chromiumPath = process.env.CHROMIUM || '/usr/bin/chromium';
const webRoot = join(repo, 'client-sdk/web');

function skipReason() {
  if (!existsSync(bin)) return `signcast binary not found at ${bin} (build it or set SIGNCAST_BIN): skipping`;
  if (!existsSync(chromiumPath)) return `chromium not found at ${chromiumPath} (apt-get install chromium): skipping`;
  return null;
}

function startSignCast() {
  const avatars = join(repo, 'avatars');
  const child = spawn(bin, ['serve', '--http', '127.0.0.1:0', '--grpc', '127.0.0.1:0', '--avatars', avatars], {
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  return new Promise((resolvePromise, reject) => {
    let out = '';
    const timer = setTimeout(() => reject(new Error(`server did not start: ${out}`)), 60000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = /http=(\S+) grpc=(\S+)/.exec(out);
      if (m) { clearTimeout(timer); resolvePromise({ child, http: m[1] }); }
    });
    child.on('exit', (code) => reject(new Error(`server exited with ${code}: ${out}`)));
  });
}

const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css', '.json': 'application/json' };

// When the server does not serve the viewer at `/` itself: serve client-sdk/web here and pass
// /v1/* HTTP requests through to it (the page's WebSocket goes to the server directly).
function startStatic(upstream) {
  const [host, port] = upstream.split(':');
  const server = createServer((req, res) => {
    if (req.url.startsWith('/v1/')) {
      const up = request({ host, port, path: req.url, method: req.method, headers: req.headers }, (r) => {
        res.writeHead(r.statusCode, r.headers);
        r.pipe(res);
      });
      up.on('error', (e) => { res.writeHead(502); res.end(String(e)); });
      req.pipe(up);
      return;
    }
    const path = normalize(join(webRoot, decodeURIComponent(req.url.split('?')[0]) === '/' ? 'index.html' : decodeURIComponent(req.url.split('?')[0])));
    if (!path.startsWith(webRoot) || !existsSync(path)) { res.writeHead(404); res.end('not found'); return; }
    res.writeHead(200, { 'content-type': types[extname(path)] || 'application/octet-stream' });
    res.end(readFileSync(path));
  });
  return new Promise((r) => server.listen(0, '127.0.0.1', () => r(server)));
}

async function servesViewer(http) {
  try {
    const res = await fetch(`http://${http}/`);
    return res.ok && (await res.text()).includes('signcast viewer');
  } catch { return false; }
}

const reason = skipReason();
test('viewer loads, connects, plays a sign, and the avatar moves on screen', { skip: reason || false, timeout: 240000 }, async () => {
  const { chromium } = require('playwright-core');
  const signcast = await startSignCast();
  let staticServer = null, browser = null;
  try {
    let url;
    if (await servesViewer(signcast.http)) {
      url = `http://${signcast.http}/?avatar=default`;
    } else {
      staticServer = await startStatic(signcast.http);
      const port = staticServer.address().port;
      url = `http://127.0.0.1:${port}/?avatar=default&ws=${encodeURIComponent(`ws://${signcast.http}/v1/stream`)}`;
    }
    browser = await chromium.launch({
      executablePath: chromiumPath,
      headless: true,
      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
        '--disable-component-update', '--disable-sync', '--no-first-run'],
    });
    const page = await browser.newPage({ viewport: { width: 900, height: 600 } });
    const logs = [];
    page.on('console', (m) => logs.push(`${m.type()}: ${m.text()}`));
    page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
    await page.goto(url);
    await page.waitForFunction(() => window.signcastViewer?.state.avatarLoaded, null, { timeout: 120000 })
      .catch((e) => { throw new Error(`avatar did not load: ${e.message}\n${logs.join('\n')}`); });

    // Long enough to catch it mid-movement: play at half speed.
    await page.evaluate(() => { window.signcastViewer.setSpeed(0.5); window.signcastViewer.play(); });
    await page.waitForFunction(() => window.signcastViewer.state.ended && window.signcastViewer.state.playing, null, { timeout: 120000 })
      .catch(async (e) => { throw new Error(`no stream: ${e.message}\n${JSON.stringify(await page.evaluate(() => window.signcastViewer.state))}\n${logs.join('\n')}`); });
    const st = await page.evaluate(() => window.signcastViewer.state);
    assert.ok(st.connected || st.ended, 'connected');
    assert.equal(st.error, null, `server error: ${JSON.stringify(st.error)}`);
    assert.ok(st.framesReceived > 10, `frames received: ${st.framesReceived}`);
    assert.ok(st.boundBones > 10, `streamed bones bound to glb nodes: ${st.boundBones}`);

    // Two moments of the sign: pause and seek so both are exact.
    const shot = async (t, name) => {
      await page.evaluate((t) => { window.signcastViewer.pause(); window.signcastViewer.seek(t); }, t);
      await page.waitForTimeout(300);
      const png = await page.screenshot();
      const dir = process.env.SIGNCAST_SCREENSHOTS || mkdtempSync(join(tmpdir(), 'signcast-shots-'));
      mkdirSync(dir, { recursive: true });
      writeFileSync(join(dir, name), png);
      // Pixels that are not the background, and a coarse fingerprint, from the WebGL canvas.
      const stats = await page.evaluate(() => {
        const c = document.getElementById('view');
        const g = document.createElement('canvas');
        g.width = 160; g.height = Math.round(160 * c.height / c.width);
        const ctx = g.getContext('2d');
        ctx.drawImage(c, 0, 0, g.width, g.height);
        const d = ctx.getImageData(0, 0, g.width, g.height).data;
        let fg = 0; const px = [];
        for (let i = 0; i < d.length; i += 4) {
          const bg = Math.abs(d[i] - 0x3a) + Math.abs(d[i + 1] - 0x41) + Math.abs(d[i + 2] - 0x50) < 12;
          if (!bg) fg++;
          px.push(d[i] + d[i + 1] + d[i + 2]);
        }
        return { fg, total: d.length / 4, px, caption: window.signcastViewer.state.caption };
      });
      return { png, ...stats, dir };
    };
    const dur = st.duration;
    const a = await shot(dur * 0.15, 'viewer-a.png');
    const b = await shot(dur * 0.55, 'viewer-b.png');
    console.log(`screenshots in ${a.dir} and ${b.dir}; foreground ${a.fg}/${a.total} and ${b.fg}/${b.total}; captions "${a.caption}" "${b.caption}"`);
    assert.ok(a.fg > a.total * 0.02 && b.fg > b.total * 0.02, 'the avatar is on screen');
    assert.notDeepEqual(a.png, b.png, 'screenshots differ');
    const changed = a.px.filter((v, i) => Math.abs(v - b.px[i]) > 30).length;
    assert.ok(changed > 20, `pixels that changed between the two moments: ${changed}`);
    assert.ok(a.caption || b.caption, 'a gloss caption is shown while a sign plays');
  } finally {
    if (browser) await browser.close();
    if (staticServer) staticServer.close();
    signcast.child.kill('SIGTERM');
  }
});
