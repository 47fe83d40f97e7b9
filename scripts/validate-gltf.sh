#!/usr/bin/env bash
# Validates glTF files (.glb, .gltf with its .bin) with the Khronos glTF-Validator and prints
# each report. Exits 0 when every file has 0 errors and 0 warnings, 1 when any has either,
# 2 on bad usage or when the validator cannot be installed or run.
#
#   scripts/validate-gltf.sh anim.glb out/anim.gltf
#
# The validator is the npm package gltf-validator (a JavaScript library; needs node >= 14).
# It lives in $KEYBAKE_NODE_PREFIX/node_modules (default: build/ of this checkout, which is
# git-ignored) and is installed there on first use when missing.
set -euo pipefail

version=2.0.0-dev.3.10
root="$(cd "$(dirname "$0")/.." && pwd)"
prefix="${KEYBAKE_NODE_PREFIX:-$root/build}"

if [ $# -eq 0 ]; then
  echo "usage: $0 FILE.glb|FILE.gltf..." >&2
  exit 2
fi
if ! command -v node >/dev/null; then
  echo "Error: node is not installed (apt-get install nodejs npm)" >&2
  exit 2
fi
if [ ! -f "$prefix/node_modules/gltf-validator/package.json" ]; then
  echo "validate-gltf: installing gltf-validator@$version into $prefix" >&2
  mkdir -p "$prefix"
  if ! npm install --prefix "$prefix" --no-audit --no-fund --silent "gltf-validator@$version" >&2; then
    echo "Error: could not install gltf-validator (npm install failed)" >&2
    exit 2
  fi
fi

exec node - "$prefix/node_modules/gltf-validator" "$@" <<'JS'
const fs = require("fs");
const path = require("path");
const [validatorPath, ...files] = process.argv.slice(2);
const validator = require(validatorPath);
const severities = ["Error", "Warning", "Info", "Hint"];

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const dir = path.dirname(file);
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // report them all
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.resolve(dir, decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  });
  const i = report.issues;
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ` +
              `${i.numInfos} infos, ${i.numHints} hints (glTF-Validator ${report.validatorVersion})`);
  for (const m of i.messages)
    console.log(`  ${severities[m.severity] || m.severity}: ${m.code} ${m.pointer || ""}: ${m.message}`);
  return i.numErrors === 0 && i.numWarnings === 0;
}

(async () => {
  let ok = true;
  for (const file of files) {
    try {
      if (!(await validate(file))) ok = false;
    } catch (e) {
      console.log(`${file}: cannot validate: ${e}`);
      ok = false;
    }
  }
  process.exit(ok ? 0 : 1);
})();
JS
