#!/usr/bin/env python3
"""A static file server for dist/ on 127.0.0.1 only, with the MIME type wasm needs.

    python3 web/serve.py DIR PORT [--quiet] [--port-file FILE]

PORT 0 picks a free port; with --port-file the chosen port is written there once the server
listens (web/run-e2e.sh uses this, so there is no race for the port). Caching is off, so a new
build is always what the browser loads.
"""

import argparse
import functools
import http.server
import os
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".json": "application/json",
        ".html": "text/html; charset=utf-8",
        ".ico": "image/x-icon",
        ".png": "image/png",
    }
    quiet = False

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()

    def log_message(self, format, *args):
        if not self.quiet:
            super().log_message(format, *args)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("dir")
    p.add_argument("port", type=int)
    p.add_argument("--quiet", action="store_true", help="do not log each request")
    p.add_argument("--port-file", help="write the port here once listening")
    a = p.parse_args()
    if not os.path.isfile(os.path.join(a.dir, "index.html")):
        sys.exit(f"serve.py: {a.dir}/index.html not found (build first: trunk build --release)")
    Handler.quiet = a.quiet
    handler = functools.partial(Handler, directory=a.dir)
    with http.server.ThreadingHTTPServer(("127.0.0.1", a.port), handler) as httpd:
        port = httpd.server_address[1]
        if a.port_file:
            tmp = a.port_file + ".tmp"
            with open(tmp, "w") as f:
                f.write(f"{port}\n")
            os.replace(tmp, a.port_file)
        print(f"serving {a.dir} on http://127.0.0.1:{port}/", flush=True)
        try:
            httpd.serve_forever()
        except KeyboardInterrupt:
            pass


if __name__ == "__main__":
    main()
