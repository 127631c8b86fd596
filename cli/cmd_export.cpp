// mofa export: a project's clip to glTF or BVH, with the editor's exporter.
#include <cstdio>

#include "args.h"
#include "commands.h"
#include "document/project_file.h"
#include "export/clip_export.h"

namespace mofa::cli {
namespace {

const char kUsage[] =
    "usage: mofa export --project P.json --out OUT.glb|OUT.gltf|OUT.bvh\n"
    "  Writes the project's generated clip (its feet locked when settings.lock_feet\n"
    "  says so), else its reference clip, with the exporter the editor's\n"
    "  File > Export uses: glTF 2.0 (skeleton, skin, a simple body mesh,\n"
    "  one animation) or BVH, chosen by the extension. Exit 1 when a file cannot be\n"
    "  read or written or the project has no clip.\n";

}  // namespace

int cmd_export(const Argv& argv) {
  Args args(argv, {"project", "out"}, {});
  if (args.help()) return std::printf("%s", kUsage), kExitOk;
  if (!args.ok()) return usage_error(kUsage, args.error());
  if (!args.positional().empty()) return usage_error(kUsage, "unexpected argument " + args.positional()[0]);
  if (!args.has("project") || !args.has("out")) return usage_error(kUsage, "--project and --out are required");
  DocumentData doc;
  std::string error;
  std::vector<std::string> warnings;
  if (!load_project(args.get("project"), &doc, &error, &warnings)) return command_error("export", error);
  for (const std::string& w : warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  const Clip* clip = doc.display_clip();
  if (!clip)
    return command_error("export",
                         args.get("project") + ": the project has no generated or reference clip to export");
  const std::string out = args.get("out");
  if (!export_clip(*clip, out, &error)) return command_error("export", error);
  std::printf("%s: %s clip, %d joints, %d frames at %.0f fps\n", out.c_str(), doc.generated ? "generated" : "reference",
              clip->num_joints(), clip->num_frames, clip->fps);
  return kExitOk;
}

}  // namespace mofa::cli
