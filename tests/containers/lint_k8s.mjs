// Checks Kubernetes manifests against the API's schemas, offline:
//  1. kubernetes-models (the OpenAPI schemas compiled to validators): types, required fields,
//     formats, enums;
//  2. kubernetes-types (the API's TypeScript definitions) through tsc: every manifest becomes a
//     typed object literal, so an unknown or misspelt field is an error (excess property check),
//     which the JSON schemas let through.
// Usage (from a folder whose node_modules has kubernetes-models, kubernetes-types, js-yaml and
// typescript): node lint_k8s.mjs OUT_DIR FILE.yaml...   Then: tsc -p OUT_DIR. Exit 1 on errors.
import fs from "node:fs";
import path from "node:path";
import yaml from "js-yaml";

const [outDir, ...files] = process.argv.slice(2);
if (!outDir || files.length === 0) {
  console.error("usage: node lint_k8s.mjs OUT_DIR FILE.yaml...");
  process.exit(2);
}
fs.mkdirSync(outDir, { recursive: true });

let failed = 0;
let checked = 0;
const imports = new Map();  // "kubernetes-types/apps/v1" -> Set of kinds
const decls = [];

for (const file of files) {
  const docs = yaml.loadAll(fs.readFileSync(file, "utf8")).filter((d) => d != null);
  for (const [i, doc] of docs.entries()) {
    const where = `${file}#${i} (${doc.kind} ${doc.metadata?.name ?? "?"})`;
    if (typeof doc.apiVersion !== "string" || typeof doc.kind !== "string") {
      console.error(`${where}: no apiVersion/kind`);
      failed++;
      continue;
    }
    // 1. The schema validators: kubernetes-models/<apiVersion>/<Kind>.
    let Model;
    try {
      Model = (await import(`kubernetes-models/${doc.apiVersion}/${doc.kind}`))[doc.kind];
    } catch {
      console.error(`${where}: unknown apiVersion/kind ${doc.apiVersion} ${doc.kind}`);
      failed++;
      continue;
    }
    try {
      new Model(doc).validate();
    } catch (e) {
      console.error(`${where}: ${e.message}`);
      failed++;
    }
    // 2. A typed literal for tsc: kubernetes-types/<group>/<version>, the core group as "core".
    const [group, version] = doc.apiVersion.includes("/")
      ? doc.apiVersion.split("/")
      : ["core", doc.apiVersion];
    const module = `kubernetes-types/${group.replace(/\.k8s\.io$/, "")}/${version}`;
    if (!imports.has(module)) imports.set(module, new Set());
    imports.get(module).add(doc.kind);
    const alias = `${module.replace(/[^A-Za-z0-9]/g, "_")}_${doc.kind}`;
    const name = `${file}_${i}`.replace(/[^A-Za-z0-9]/g, "_");
    decls.push(`// ${where}\nexport const ${name}: ${alias} = ${JSON.stringify(doc, null, 2)};\n`);
    checked++;
  }
}

const head = [...imports]
  .map(([module, kinds]) => {
    const alias = (k) => `${module.replace(/[^A-Za-z0-9]/g, "_")}_${k}`;
    return `import type { ${[...kinds].map((k) => `${k} as ${alias(k)}`).join(", ")} } from "${module}";`;
  })
  .join("\n");
fs.writeFileSync(path.join(outDir, "manifests.ts"), `${head}\n\n${decls.join("\n")}`);
fs.writeFileSync(
  path.join(outDir, "tsconfig.json"),
  JSON.stringify({
    compilerOptions: {
      strict: true, noEmit: true, module: "es2022", moduleResolution: "node", target: "es2022",
      types: [], skipLibCheck: true,
    },
    files: ["manifests.ts"],
  }),
);
console.log(`kubernetes-models: ${checked} objects checked, ${failed} failed`);
process.exit(failed ? 1 : 0);
