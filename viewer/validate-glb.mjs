// Validates .glb files with the Khronos glTF-Validator (npm gltf-validator, pinned in package-lock.json),
// offline. Prints one JSON line per file {file, errors, warnings, infos, messages} and exits 1 if any file
// has an error. Usage: node validate-glb.mjs FILE.glb...
import { validateBytes } from 'gltf-validator';
import { readFileSync } from 'node:fs';

let failed = false;
for (const file of process.argv.slice(2)) {
  const report = await validateBytes(new Uint8Array(readFileSync(file)), { maxIssues: 50 });
  const i = report.issues;
  console.log(JSON.stringify({ file, errors: i.numErrors, warnings: i.numWarnings, infos: i.numInfos,
    messages: i.messages.map((m) => `${m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`) }));
  failed = failed || i.numErrors > 0;
}
process.exit(failed ? 1 : 0);
