// What every CLI verb shares: the global options, the client, error reporting, output.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "absl/status/status.h"
#include "client/cpp/clearflow_client.h"

namespace clearflow::cli {

using json = nlohmann::ordered_json;

struct CliContext {
  std::string server = "127.0.0.1:50071";
  bool json_output = false;
  bool progress = false;   // --progress: print the server's progress of each call on stderr
  std::string request_id;  // --request-id: x-request-id of the verb's calls ("" = fresh)

  // Made on first use, with the progress printer and the request id applied.
  client::ClearFlowClient& Client();

 private:
  std::unique_ptr<client::ClearFlowClient> client_;
};

// A verb: its subcommand and what runs when it was chosen (returns the exit code).
struct Verb {
  CLI::App* command;
  std::function<int()> run;
};

// Adds --json, --progress and --request-id to a subcommand so they may stand after the verb
// as well as before it.
void AddJsonFlag(CLI::App* command, CliContext& context);
// --page-size N / --page-token T of the list verbs (datasets, objects): without either the
// verb follows every page; with one it shows that page and its next_page_token.
struct PageOptions {
  int32_t size = 0;
  std::string token;
  bool one_page() const { return size != 0 || !token.empty(); }
};
void AddPageOptions(CLI::App* command, PageOptions& page);

// The global forms of --progress and --request-id (before the verb).
void AddGlobalOperationFlags(CLI::App& app, CliContext& context);

// Prints one progress update on stderr: "stage  42%" (a line per visible change), or with
// --json one JSON object per line {"request_id", "method", "stage", "fraction", "done"[,
// "code", "message"]}.
void PrintProgress(const v1::OperationProgress& progress, bool json);

// How Fail prints errors: JSON when the verb runs with --json. Set once by main() after the
// command line is parsed (--json may follow the verb).
void SetJsonErrors(bool json);

// Prints the error on stderr and returns the exit code: 2 for the caller's mistakes
// (INVALID_ARGUMENT, OUT_OF_RANGE), 3 for NOT_FOUND, 1 otherwise. Plain: "clearflow: CODE:
// message", then a line "  FIELD: DESCRIPTION" per field violation ("  limit SUBJECT:
// DESCRIPTION" per quota violation). With JSON errors one object {"code", "message",
// "field_violations": [{"field", "description"}], "quota_violations": [{"subject",
// "description"}]} (the lists only when not empty).
int Fail(const absl::Status& status);

// "v0=a0,v1=a1,..." (a transfer function's control points, value = opacity) into pairs; an
// error quotes `spec` (the whole option value) after `flag` and names the bad point.
absl::StatusOr<std::vector<std::pair<double, double>>> ParseControlPoints(
    const std::string& points, const std::string& flag, const std::string& spec);

// Writes bytes to a file; an error names the path.
absl::Status WriteFile(const std::string& path, const std::string& bytes);

// A --item spec OBJECT[:COLOR_BY[:COLOR_MAP[:OPACITY]]] (render, interactive).
absl::StatusOr<v1::RenderItem> ParseRenderItem(const std::string& spec, bool legend);

void AddDatasetVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
void AddIntegralVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
void AddSessionVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
void AddInteractiveVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
// operation_verbs.cc: watch ID, cancel ID.
void AddOperationVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
void AddFamilyVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
// visibility_verbs.cc: visibility; and the picture `render --depth-complexity` writes.
void AddVisibilityVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
void AddGlyphVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
void AddReformVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
// split_verbs.cc: split (hierarchical splitting, Paper C).
void AddSplitVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
// seeding_verbs.cc: seed-surfaces (expressive seeding, Paper E).
void AddSeedingVerbs(CLI::App& app, CliContext& context, std::vector<Verb>& verbs);
int RunDepthComplexityRender(CliContext& context, const std::string& session,
                             const std::vector<std::string>& objects, const v1::Camera& camera,
                             uint32_t width, uint32_t height, const std::string& out);

}  // namespace clearflow::cli
