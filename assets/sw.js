// Service worker of the DP Lab page: lets the app start offline once it has been opened.
// Network first, cache as the fallback, so that a new build is used as soon as it is online.
// index.html does not register it on localhost/127.0.0.1 or with #dev in the URL.
var cacheName = 'dp-lab-pwa-v1';
var filesToCache = [
  './',
  './index.html',
  './dp-lab.js',
  './dp-lab_bg.wasm',
  './manifest.json',
  './assets/icon-256.png',
];

self.addEventListener('install', function (e) {
  e.waitUntil(
    caches.open(cacheName).then(function (cache) {
      return cache.addAll(filesToCache);
    })
  );
});

self.addEventListener('activate', function (e) {
  e.waitUntil(
    caches.keys().then(function (names) {
      return Promise.all(names.filter(function (n) { return n !== cacheName; }).map(function (n) {
        return caches.delete(n);
      }));
    })
  );
});

self.addEventListener('fetch', function (e) {
  if (e.request.method !== 'GET') return;
  e.respondWith(
    fetch(e.request).then(function (response) {
      if (response.ok && new URL(e.request.url).origin === self.location.origin) {
        var copy = response.clone();
        caches.open(cacheName).then(function (cache) { cache.put(e.request, copy); });
      }
      return response;
    }).catch(function () {
      return caches.match(e.request).then(function (cached) {
        return cached || Response.error();
      });
    })
  );
});
