// Drives Debian's chromium (playwright-core) against a running pbi-display for
// tests/e2e/display/browser_test.cpp:
//   node browser.js URL SHOT_DIR SCENARIO
// Two independent browser contexts (two browsers: own WebSocket, own client id) open the
// page. Lines on stdout: "CLIENT <a|b> <id>", "READY <what>" (then it waits for one line
// on stdin before going on), "SHOT <path>", "DONE"; on failure "FAIL <why>" and exit 1.
// Every wait is for a condition on the page, with a deadline; no sleeps.
'use strict';
const { chromium } = require('playwright-core');
const path = require('path');
const readline = require('readline');

const [url, shots, scenario, token] = process.argv.slice(2);
const T = 90000;
const lines = [];
let wake = null;
readline.createInterface({ input: process.stdin }).on('line', (l) => { lines.push(l); if (wake) { wake(); wake = null; } });
function nextLine() {
  return new Promise((resolve) => {
    const take = () => resolve(lines.shift());
    if (lines.length) take(); else wake = take;
  });
}
const say = (s) => process.stdout.write(s + '\n');

async function shot(page, name) {
  const p = path.join(shots, name + '.png');
  await page.screenshot({ path: p });
  say('SHOT ' + p);
}

async function open(browser, name, query = '') {
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await ctx.newPage();
  page.on('pageerror', (e) => say('PAGEERROR ' + name + ' ' + e.message));
  await page.goto(url + query);
  await page.waitForFunction(() => document.body.dataset.client, null, { timeout: T });
  const id = await page.evaluate(() => document.body.dataset.client);
  say(`CLIENT ${name} ${id}`);
  return page;
}

// The robot's pose as page `p` shows it (the #robots line), or null.
const pose = (p) => p.evaluate(() => {
  const d = document.querySelector('#robots .robot[data-x]');
  return d ? { x: Number(d.dataset.x), y: Number(d.dataset.y) } : null;
});

async function waitNear(page, x, y, tol) {
  await page.waitForFunction(([x, y, tol]) => {
    const d = document.querySelector('#robots .robot[data-x]');
    return d && Math.hypot(Number(d.dataset.x) - x, Number(d.dataset.y) - y) < tol;
  }, [x, y, tol], { timeout: T, polling: 100 });
}

async function clickWorld(page, x, y) {
  const c = await page.evaluate(([x, y]) => window.pbiView.worldToClient(x, y), [x, y]);
  await page.mouse.click(c.x, c.y);
}

async function moveScenario(a, b) {
  // Both show the robot; A clicks a Goto; both see it move away from home and arrive.
  await a.waitForFunction(() => document.querySelector('#robots .robot[data-x]'), null, { timeout: T });
  await b.waitForFunction(() => document.querySelector('#robots .robot[data-x]'), null, { timeout: T });
  const start = await pose(b);
  say(`START ${start.x} ${start.y}`);
  await clickWorld(a, 1.5, 0.8);
  // B sees it moving (half way) before it arrives, and the planned path drawn.
  await b.waitForFunction(([x0, y0]) => {
    const d = document.querySelector('#robots .robot[data-x]');
    return d && Math.hypot(Number(d.dataset.x) - x0, Number(d.dataset.y) - y0) > 0.5;
  }, [start.x, start.y], { timeout: T, polling: 50 });
  const path = await b.evaluate(() => { const p = window.pbiView.states.get('robot/path'); const v = p && [...p.values()][0]; return v ? v.waypoints.length : 0; });
  say(`PATH ${path}`);
  await shot(b, 'move-b-moving');
  await waitNear(a, 1.5, 0.8, 0.15);
  await waitNear(b, 1.5, 0.8, 0.15);
  say('ARRIVED');
  await shot(a, 'move-a-arrived');
  await shot(b, 'move-b-arrived');
  // A drags along the robot's heading: a Move; then B presses Stop.
  const from = await a.evaluate(() => window.pbiView.worldToClient(0.5, -0.5));
  const to = await a.evaluate(() => window.pbiView.worldToClient(1.0, -0.5));
  await a.mouse.move(from.x, from.y);
  await a.mouse.down();
  await a.mouse.move(to.x, to.y, { steps: 5 });
  await a.mouse.up();
  await a.waitForFunction(() => [...document.querySelectorAll('#feed li')].some((l) => l.textContent.includes('move sent')), null, { timeout: T });
  await b.click('#stop');
  await b.waitForFunction(() => [...document.querySelectorAll('#feed li')].some((l) => l.textContent.includes('stop sent')), null, { timeout: T });
  say('CONTROLS');
}

async function suggestionScenario(a, b) {
  await a.waitForFunction(() => document.querySelector('#robots .robot[data-x]'), null, { timeout: T });
  say('READY suggestion-1');
  const id1 = await nextLine();
  for (const p of [a, b]) {
    // state 1 is the second primitive: "from step 2", as the feed says it.
    await p.waitForFunction((id) => {
      const s = document.getElementById('suggestion');
      return s.dataset.suggestion === id && Number(s.dataset.ghost) > 0 && s.textContent.includes('"one" from step 2,');
    }, id1, { timeout: T });
  }
  say('SHOWN ' + id1);
  for (const p of [a, b]) {
    await p.waitForFunction(() => document.getElementById('trellis-best').dataset.best === 'one/1', null, { timeout: T });
  }
  say('TRELLIS');
  await shot(a, 'suggestion-a-ghost');
  await b.click('#decline');
  for (const p of [a, b]) {
    await p.waitForFunction(() => !document.getElementById('suggestion').dataset.suggestion, null, { timeout: T });
  }
  say('CLEARED ' + id1);
  await shot(a, 'suggestion-a-cleared');
  say('READY suggestion-2');
  const id2 = await nextLine();
  for (const p of [a, b]) {
    await p.waitForFunction((id) => document.getElementById('suggestion').dataset.suggestion === id, id2, { timeout: T });
  }
  await a.click('#accept');
  for (const p of [a, b]) {
    await p.waitForFunction(() => !document.getElementById('suggestion').dataset.suggestion, null, { timeout: T });
  }
  say('ACCEPTED ' + id2);
  await waitNear(b, 0.5, -0.5, 0.15);
  say('RAN');
  await shot(b, 'suggestion-b-accepted-ran');
  // Two candidates: "one or three?", b picks three.
  say('READY suggestion-3');
  const id3 = await nextLine();
  for (const p of [a, b]) {
    await p.waitForFunction((id) => document.getElementById('suggestion').dataset.suggestion === id &&
      document.querySelectorAll('#candidates button').length === 2, id3, { timeout: T });
  }
  await shot(b, 'suggestion-b-candidates');
  await b.click('#candidates button[data-program="three"]');
  for (const p of [a, b]) {
    await p.waitForFunction(() => !document.getElementById('suggestion').dataset.suggestion &&
      document.getElementById('candidates').hidden, null, { timeout: T });
  }
  say('PICKED ' + id3);
}

async function editorScenario(a, b, browser) {
  await a.waitForFunction(() => document.querySelector('#robots .robot[data-x]'), null, { timeout: T });
  await a.click('#palette button[data-tool="Goto"]');
  await clickWorld(a, 1.0, 1.0);
  await clickWorld(a, 2.0, -0.5);
  await a.click('#palette button[data-tool="VacuumOn"]');
  await a.fill('#program-name', 'gui-test');
  await a.waitForFunction(() => document.querySelectorAll('#editor-steps li').length === 3, null, { timeout: T });
  await shot(a, 'editor-a-program');
  await a.click('#save-program');
  await a.waitForFunction(() => [...document.querySelectorAll('#feed li')].some((l) => l.textContent.includes('save_program sent')), null, { timeout: T });
  say('SAVED');
  say('READY library');
  const libraryChecked = (await nextLine()) === 'check-library';
  if (libraryChecked) {
    for (const p of [a, b]) {
      await p.waitForFunction(() => document.querySelector('#programs .program[data-program="gui-test"]'), null, { timeout: T });
    }
    say('LISTED');
    await shot(b, 'editor-b-library');
  }
  // A browser that joins now gets the whole current state at once: robot, map, library.
  const c = await open(browser, 'c');
  await c.waitForFunction((listed) => document.querySelector('#robots .robot[data-x]') &&
    window.pbiView.states.get('robot/map') && window.pbiView.states.get('robot/map').size > 0 &&
    (!listed || document.querySelector('#programs .program[data-program="gui-test"]')), libraryChecked, { timeout: T });
  say('LATE');
  await shot(c, 'editor-c-late-joiner');
  // Deleted with `pbi program delete`: every open page drops it.
  if (libraryChecked && (await nextLine()) === 'check-deleted') {
    for (const p of [a, b, c]) {
      await p.waitForFunction(() => !document.querySelector('#programs .program[data-program="gui-test"]'), null, { timeout: T });
    }
    say('UNLISTED');
  }
}

async function tokenScenario(a, b) {
  // A was opened with the display's access token, B without: B's click is refused (its
  // feed says why), A's runs, and B watches the robot arrive.
  await a.waitForFunction(() => document.querySelector('#robots .robot[data-x]'), null, { timeout: T });
  await b.waitForFunction(() => document.querySelector('#robots .robot[data-x]'), null, { timeout: T });
  await clickWorld(b, 1.0, -0.5);
  await b.waitForFunction(() => [...document.querySelectorAll('#feed li.bad')]
    .some((li) => li.textContent.includes('no access token')), null, { timeout: T });
  say('REFUSED');
  await shot(b, 'token-b-refused');
  await clickWorld(a, 1.2, 0.6);
  await waitNear(b, 1.2, 0.6, 0.15);
  say('ARRIVED');
}

(async () => {
  const browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
           '--disable-sync', '--no-first-run', '--no-proxy-server', '--disable-dev-shm-usage'],
  });
  try {
    const a = await open(browser, 'a', scenario === 'token' ? '?token=' + encodeURIComponent(token) : '');
    const b = await open(browser, 'b');
    if (scenario === 'move') await moveScenario(a, b);
    else if (scenario === 'suggestion') await suggestionScenario(a, b);
    else if (scenario === 'editor') await editorScenario(a, b, browser);
    else if (scenario === 'token') await tokenScenario(a, b);
    else throw new Error('unknown scenario ' + scenario);
    say('DONE');
  } catch (e) {
    say('FAIL ' + String(e && e.message ? e.message : e).split('\n')[0]);
    process.exitCode = 1;
  } finally {
    await browser.close();
    process.exit();
  }
})();
