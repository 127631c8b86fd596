// Runs the Khronos glTF-Validator (npm package gltf-validator) on one file
// and prints its issue counts as JSON: {"errors": N, "warnings": N, "messages": [...]}.
// Usage: NODE_PATH=<dir with node_modules> node gltf_validate.js FILE
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
validator.validateBytes(bytes, {
  uri: path.basename(file),
  externalResourceFunction: (uri) => Promise.reject(new Error('external resource ' + uri)),
}).then((report) => {
  const messages = report.issues.messages.map((m) => `${m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`);
  console.log(JSON.stringify({errors: report.issues.numErrors, warnings: report.issues.numWarnings,
                              infos: report.issues.numInfos, messages}));
}).catch((e) => { console.error(String(e)); process.exit(2); });
