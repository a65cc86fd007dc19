// The Khronos glTF validator (npm gltf-validator, pinned in package.json) on glTF files.
//
//   node tests/tools/validate_gltf.mjs FILE.glb|FILE.gltf ...
//
// For each file prints one JSON line: {"file", "errors", "warnings", "infos", "hints",
// "messages": ["ERROR CODE pointer: message", ...]} (errors and warnings listed; infos and hints
// only counted), and exits 1 when any file has an error, 2 when a file cannot be read.
// External resources (the .bin and images of a .gltf) are read relative to the file.
import { readFile } from "node:fs/promises";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(import.meta.url);
const validator = require("gltf-validator");
const SEVERITY = ["ERROR", "WARNING", "INFO", "HINT"];

async function validate(file) {
  const data = new Uint8Array(await readFile(file));
  const folder = path.dirname(file);
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    maxIssues: 0,
    externalResourceFunction: (uri) =>
      readFile(path.resolve(folder, decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const issues = report.issues;
  const messages = issues.messages
    .filter((m) => m.severity <= 1)
    .map((m) => `${SEVERITY[m.severity]} ${m.code} ${m.pointer ?? ""}: ${m.message}`);
  return {
    file, errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos,
    hints: issues.numHints, messages,
  };
}

let status = 0;
for (const file of process.argv.slice(2)) {
  try {
    const r = await validate(file);
    if (r.errors > 0) status = Math.max(status, 1);
    console.log(JSON.stringify(r));
  } catch (err) {
    console.log(JSON.stringify({ file, errors: -1, messages: [`cannot validate: ${err}`] }));
    status = 2;
  }
}
process.exit(status);
