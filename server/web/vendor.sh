#!/usr/bin/env bash
# Produces assets/vendor/ from the npm packages pinned in package.json / package-lock.json.
# Run by hand when a version changes (needs Node and npm; `cargo build` does not): the files it
# writes are committed, embedded into sphd and served from /assets/vendor/.
set -euo pipefail
cd "$(dirname "$0")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp package.json package-lock.json "$work/"
(cd "$work" && npm ci --no-audit --no-fund --ignore-scripts --silent)
m="$work/node_modules"
out=assets/vendor
rm -rf "$out"
mkdir -p "$out/uplot" "$out/three"
cp "$m/uplot/dist/uPlot.esm.js" "$m/uplot/dist/uPlot.min.css" "$m/uplot/LICENSE" "$out/uplot/"
cp "$m/three/build/three.module.js" "$m/three/build/three.core.js" "$m/three/LICENSE" "$out/three/"
# OrbitControls imports the bare specifier 'three', which a browser resolves only through an
# import map (an inline script, which the page's CSP forbids): point it at the file instead.
sed "s#from 'three'#from './three.module.js'#" \
    "$m/three/examples/jsm/controls/OrbitControls.js" > "$out/three/OrbitControls.js"
for p in uplot three; do
    node -e "const p=require('$m/$p/package.json'); console.log(p.name + ' ' + p.version)"
done > "$out/VERSIONS"
cat "$out/VERSIONS"
