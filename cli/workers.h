// Data-parallel workers for `mofa train` and `mofa bench train`:
//   --nproc N                 this command starts N local workers (itself
//                             again, with --rank/--world-size/--store) and
//                             watches them
//   --rank R --world-size W   one worker of a run on several machines, meeting
//   --master HOST:PORT        at rank 0's TCPStore (or --store FILE, a FileStore
//                             on a filesystem every worker sees)
//   --timeout S               rendezvous and collective timeout (default 120)
#pragma once

#include <string>

#include "args.h"
#include "commands.h"
#include "train/collective.h"

namespace mofa::cli {

struct WorldArgs {
  int nproc = 1;
  WorldOptions world;
  bool parallel() const { return nproc > 1 || world.world > 1; }
};

// The option names above, for a command's Args.
inline const std::set<std::string> kWorldOptions = {"nproc",  "rank",  "world-size",
                                                    "master", "store", "timeout"};
extern const char kWorldUsage[];

// False with *error (a usage error) for bad or conflicting values.
bool parse_world_args(Args& args, WorldArgs* out, std::string* error);

// Starts `nproc` copies of `mofa <command> <args>` (args without --nproc)
// as ranks 0..nproc-1 meeting through a FileStore in `store_dir`, forwards
// SIGINT/SIGTERM to them and waits. When one dies or fails, the others get
// SIGTERM (SIGKILL after 10 s) and the message names the rank and how it
// ended. Returns the exit code: 0 when every worker exited 0.
int launch_workers(const Argv& command, const Argv& args, int nproc, const std::string& store_dir);

}  // namespace mofa::cli
