// Validates a glTF/GLB file with the Khronos glTF-Validator (npm gltf-validator) and prints
// its issue counts; exit 1 when it reports errors or warnings, 77 when the validator is not
// installed (ctest then skips). Usage: node validate_gltf.mjs FILE.glb
import { readFile } from "node:fs/promises";
import { createRequire } from "node:module";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const require = createRequire(path.join(here, "..", "..", "web", "package.json"));
let validator;
try {
  validator = require("gltf-validator");
} catch {
  console.log("SKIP: gltf-validator is not installed (run scripts/setup, which runs npm ci in web/)");
  process.exit(77);
}
const file = process.argv[2];
const report = await validator.validateBytes(new Uint8Array(await readFile(file)), {
  uri: path.basename(file),
  maxIssues: 50,
});
const { numErrors, numWarnings, numInfos, messages } = report.issues;
console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos`);
for (const m of messages) console.log(`  ${m.severity} ${m.code} ${m.pointer ?? ""}: ${m.message}`);
process.exit(numErrors + numWarnings > 0 ? 1 : 0);
