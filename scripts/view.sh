#!/usr/bin/env bash
# Serves the replay viewer (examples/survival/viewer/) and a replay on this machine and prints the address to
# open in a browser. Usage: scripts/view.sh FILE [--port P]
#   FILE  a replay written by `survival --record FILE` or `transfer --record FILE` (docs/OUTPUTS.md)
#   P     the port (default: a free one)
# Uses Debian's /usr/bin/python3 (http.server), listens on 127.0.0.1 only, and runs until Ctrl-C. Over SSH,
# forward the port (ssh -L P:127.0.0.1:P host) and open the same address locally.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
usage="usage: scripts/view.sh FILE [--port P]"
file=""
port=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --port) port="${2:?$usage}"; shift 2 ;;
    -h|--help) echo "$usage"; exit 0 ;;
    *) [[ -z $file ]] || { echo "$usage" >&2; exit 2; }; file="$1"; shift ;;
  esac
done
[[ -n $file ]] || { echo "$usage" >&2; exit 2; }
[[ -f $file ]] || { echo "view.sh: $file: no such file" >&2; exit 2; }
python=/usr/bin/python3
[[ -x $python ]] || python=python3

# A folder with the viewer's files and the replay, so that one server serves both.
serve=$(mktemp -d "${TMPDIR:-/tmp}/embevo-view.XXXXXX")
trap 'rm -rf "$serve"' EXIT
for f in "$root"/examples/survival/viewer/*; do ln -s "$f" "$serve/"; done
name=$(basename "$file")
ln -s "$(cd "$(dirname "$file")" && pwd)/$name" "$serve/replay-$name"

if [[ -z $port ]]; then
  port=$("$python" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')
fi
query=$("$python" -c 'import sys, urllib.parse; print(urllib.parse.quote(sys.argv[1]))' "replay-$name")
echo "view.sh: open http://127.0.0.1:$port/index.html?replay=$query   (Ctrl-C stops the server)"
cd "$serve"
# The server logs every request on stderr: kept aside, shown only if it stops by itself (e.g. the port is taken).
log="$serve.log"
trap 'rm -rf "$serve" "$log"' EXIT
status=0
"$python" -m http.server "$port" --bind 127.0.0.1 >/dev/null 2>"$log" || status=$?
if [[ $status -ne 0 && $status -ne 130 ]]; then
  echo "view.sh: the server stopped: $(tail -n 1 "$log")" >&2
  exit 1
fi
