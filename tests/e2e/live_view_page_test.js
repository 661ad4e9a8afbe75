// The live view page's script (client/cpp/live_view.cc kPage) under Node with a fake DOM and
// fetch: a drag turns the camera 0.3 degrees per pixel, the wheel zooms, and only one /camera
// request is in flight: moves made meanwhile are sent together, newest values, once it returns;
// a click (press and release in place) asks /pick for the image pixel under it.
//   node live_view_page_test.js client/cpp/live_view.cc
'use strict';
const fs = require('fs');
const vm = require('vm');
const assert = require('assert');

const source = fs.readFileSync(process.argv[2], 'utf8');
const script = source.match(/<script>([\s\S]*?)<\/script>/)[1];

const listeners = {};
const view = {
  addEventListener: (type, fn) => { listeners[type] = fn; },
  setPointerCapture: () => {},
  // Shown at 200 x 100 CSS pixels from (0, 0); the image is 400 x 200.
  getBoundingClientRect: () => ({left: 0, top: 0, width: 200, height: 100}),
  naturalWidth: 400,
  naturalHeight: 200,
};
const requests = [];  // [url, resolve]
function fakeFetch(url) {
  return new Promise(resolve => requests.push([url, body => resolve({ok: true, json: () => Promise.resolve(body)})]));
}
const context = {document: {getElementById: () => view}, fetch: fakeFetch, Math, Object};
vm.createContext(context);
vm.runInContext(script, context);
const settle = () => new Promise(r => setImmediate(r));
const param = (url, key) => Number(new URL(url, 'http://x').searchParams.get(key));

(async () => {
  // The page first asks for the camera.
  assert.strictEqual(requests.length, 1);
  assert.strictEqual(requests[0][0], '/camera');
  requests.shift()[1]({azimuth: 30, elevation: 25, zoom: 1});
  await settle();
  // Drag 100 px right, 20 px down: azimuth -30 degrees, elevation +6.
  listeners.pointerdown({clientX: 10, clientY: 10, pointerId: 1});
  listeners.pointermove({clientX: 110, clientY: 30});
  assert.strictEqual(requests.length, 1);
  assert.ok(Math.abs(param(requests[0][0], 'azimuth') - 0) < 1e-9, requests[0][0]);
  assert.ok(Math.abs(param(requests[0][0], 'elevation') - 31) < 1e-9, requests[0][0]);
  // Two more moves while it is in flight: no new request yet.
  listeners.pointermove({clientX: 120, clientY: 30});
  listeners.pointermove({clientX: 130, clientY: 30});
  assert.strictEqual(requests.length, 1);
  requests.shift()[1]({azimuth: 0, elevation: 31, zoom: 1});
  await settle();
  // Then one request with the newest camera (-6 degrees more).
  assert.strictEqual(requests.length, 1);
  assert.ok(Math.abs(param(requests[0][0], 'azimuth') + 6) < 1e-9, requests[0][0]);
  requests.shift()[1]({azimuth: -6, elevation: 31, zoom: 1});
  await settle();
  assert.strictEqual(requests.length, 0);
  // Releasing ends the drag; the wheel zooms in (deltaY < 0) and never past 89 degrees elevation.
  listeners.pointerup({});
  listeners.pointermove({clientX: 500, clientY: 500});
  assert.strictEqual(requests.length, 0);
  let prevented = false;
  listeners.wheel({deltaY: -500, preventDefault: () => { prevented = true; }});
  assert.ok(prevented);
  assert.strictEqual(requests.length, 1);
  assert.ok(param(requests[0][0], 'zoom') > 1.5, requests[0][0]);
  requests.shift()[1]({azimuth: -6, elevation: 31, zoom: 1.65});
  await settle();
  listeners.pointerdown({clientX: 0, clientY: 0, pointerId: 1});
  listeners.pointermove({clientX: 0, clientY: 1000});
  assert.strictEqual(param(requests[0][0], 'elevation'), 89);
  listeners.pointerup({clientX: 0, clientY: 1000});
  assert.strictEqual(requests.length, 1, 'a drag is not a click');
  requests.shift()[1]({azimuth: -6, elevation: 89, zoom: 1.65});
  await settle();
  // A click at CSS (50, 25): image pixel (100, 50).
  listeners.pointerdown({clientX: 50, clientY: 25, pointerId: 1});
  listeners.pointerup({clientX: 51, clientY: 25});
  assert.strictEqual(requests.length, 1);
  assert.strictEqual(requests[0][0], '/pick?x=102&y=50');
  console.log('live view page: ok');
})().catch(e => { console.error(e); process.exit(1); });
