// Verbs that follow or stop a request running on the server, named by its x-request-id
// (give a compute verb `--request-id ID` to choose it in advance):
//   clearflow stream-surface ... --request-id job7 &   clearflow watch job7   clearflow cancel job7
#include <iostream>
#include <memory>

#include "client/cpp/cli/api_names.h"
#include "client/cpp/cli/cli_context.h"

namespace clearflow::cli {
namespace {

json ProgressJson(const v1::OperationProgress& p) {
  json out = {{"request_id", p.request_id()},
              {"method", p.method()},
              {"stage", OperationStageName(p.stage())},
              {"fraction", p.fraction()},
              {"done", p.done()}};
  if (p.done()) {
    out["code"] = absl::StatusCodeToString(static_cast<absl::StatusCode>(p.code()));
    out["message"] = p.message();
  }
  return out;
}

}  // namespace

void AddOperationVerbs(CLI::App& app, CliContext& c, std::vector<Verb>& verbs) {
  auto id = std::make_shared<std::string>();
  {
    auto* command = app.add_subcommand(
        "watch", "follow a running request's progress until it ends (exit status = its code)");
    command->add_option("request_id", *id, "the request's x-request-id")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, id] {
                       // Updates go to stdout here: they are this verb's result.
                       v1::OperationProgress last;
                       absl::Status s = c.Client().WatchOperation(
                           *id, [&](const v1::OperationProgress& p) {
                             last = p;
                             if (c.json_output)
                               std::cout << ProgressJson(p).dump() << std::endl;
                             else
                               std::cout << OperationStageName(p.stage()) << "  "
                                         << int(p.fraction() * 100) << "%"
                                         << (p.done() ? "  done" : "") << std::endl;
                           });
                       if (!s.ok()) return Fail(s);
                       if (last.done() && last.code() != 0)
                         return Fail(absl::Status(static_cast<absl::StatusCode>(last.code()),
                                                  last.message()));
                       return 0;
                     }});
  }
  {
    auto* command = app.add_subcommand(
        "cancel", "ask a running request to stop; it ends with CANCELLED and frees its memory");
    command->add_option("request_id", *id, "the request's x-request-id")->required();
    AddJsonFlag(command, c);
    verbs.push_back({command, [&c, id] {
                       auto p = c.Client().CancelOperation(*id);
                       if (!p.ok()) return Fail(p.status());
                       if (c.json_output)
                         std::cout << ProgressJson(*p).dump(2) << std::endl;
                       else
                         std::cout << "cancel requested: " << p->method() << " at "
                                   << (p->stage() == v1::OPERATION_STAGE_UNSPECIFIED
                                           ? "-"
                                           : OperationStageName(p->stage()))
                                   << " " << int(p->fraction() * 100) << "%"
                                   << (p->done() ? " (already done)" : "") << std::endl;
                       return 0;
                     }});
  }
}

}  // namespace clearflow::cli
