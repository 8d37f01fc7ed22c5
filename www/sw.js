// Service worker: the app works offline after one visit and never talks to
// another origin. Every file of the app is cached at install; requests are
// answered from the network when it is up (so a rebuilt app is picked up)
// and from the cache when it is not. Requests to other origins are refused.
const CACHE = 'gyrodrift-v1';
const FILES = [
  './',
  'index.html',
  'manifest.webmanifest',
  'icon.svg',
  'css/app.css',
  'js/app.js',
  'js/pool.js',
  'js/worker.js',
  'js/charts.js',
  'js/csv.js',
  'study.html',
  'js/study.js',
  'js/spheremap.js',
  'js/form.js',
  'js/spec.js',
  'js/formats.js',
  'js/core.js',
  'js/results.js',
  'js/compare.js',
  'js/estimate.js',
  'js/require.js',
  'js/devices.js',
  'vendor/uplot/uPlot.esm.js',
  'vendor/uplot/uPlot.min.css',
  'pkg/gyrodrift.js',
  'pkg/gyrodrift_bg.wasm',
];

self.addEventListener('install', (e) => {
  e.waitUntil(
    caches
      .open(CACHE)
      .then((c) => c.addAll(FILES))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (e) => {
  e.waitUntil(
    caches
      .keys()
      .then((keys) => Promise.all(keys.filter((k) => k !== CACHE).map((k) => caches.delete(k))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener('fetch', (e) => {
  const url = new URL(e.request.url);
  if (url.origin !== self.location.origin) {
    e.respondWith(Response.error());
    return;
  }
  if (e.request.method !== 'GET') return;
  e.respondWith(
    fetch(e.request)
      .then((r) => {
        if (r.ok) {
          const copy = r.clone();
          caches.open(CACHE).then((c) => c.put(e.request, copy));
        }
        return r;
      })
      .catch(() =>
        caches.match(e.request, { ignoreSearch: true }).then((r) => r || Response.error()),
      ),
  );
});
