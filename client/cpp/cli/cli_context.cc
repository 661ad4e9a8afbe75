#include "client/cpp/cli/cli_context.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/cpp/cli/api_names.h"
#include "common/status/field_violation.h"

namespace clearflow::cli {

client::ClearFlowClient& CliContext::Client() {
  if (!client_) {
    client_ = std::make_unique<client::ClearFlowClient>(server);
    client_->SetRequestId(request_id);
    if (progress) {
      const bool json = json_output;
      client_->SetProgressCallback(
          [json](const v1::OperationProgress& p) { PrintProgress(p, json); });
    }
  }
  return *client_;
}

void AddJsonFlag(CLI::App* command, CliContext& context) {
  command->add_flag("--json", context.json_output, "print results as JSON on stdout");
  AddGlobalOperationFlags(*command, context);
}

void AddPageOptions(CLI::App* command, PageOptions& page) {
  command->add_option("--page-size", page.size,
                      "show one page of at most N entries (the server allows 1..1000) and its "
                      "next_page_token; default: every page");
  command->add_option("--page-token", page.token,
                      "the page after the one whose next_page_token this is");
}

void AddGlobalOperationFlags(CLI::App& app, CliContext& context) {
  app.add_flag("--progress", context.progress,
               "print the server's progress (stage, percent done) on stderr while it works");
  app.add_option("--request-id", context.request_id,
                 "x-request-id for the calls, so `clearflow watch/cancel ID` can find them");
}

void PrintProgress(const v1::OperationProgress& p, bool json) {
  // One line per visible change: the printer sees every update the server sends, which may
  // be many per percent.
  static std::mutex mutex;
  static std::string last;
  std::lock_guard<std::mutex> lock(mutex);
  const int percent = int(std::floor(p.fraction() * 100));
  std::string key = p.request_id() + '|' + OperationStageName(p.stage()) + '|' +
                    std::to_string(percent) + (p.done() ? "|done" : "");
  if (key == last) return;
  last = std::move(key);
  if (json) {
    nlohmann::ordered_json line = {{"request_id", p.request_id()},
                                   {"method", p.method()},
                                   {"stage", OperationStageName(p.stage())},
                                   {"fraction", p.fraction()},
                                   {"done", p.done()}};
    if (p.done()) {
      line["code"] = absl::StatusCodeToString(static_cast<absl::StatusCode>(p.code()));
      line["message"] = p.message();
    }
    std::cerr << line.dump() << std::endl;
    return;
  }
  std::cerr << p.method() << ": "
            << (p.stage() == v1::OPERATION_STAGE_UNSPECIFIED ? "-" : OperationStageName(p.stage()))
            << "  " << percent << "%";
  if (p.done())
    std::cerr << "  done"
              << (p.code() == 0 ? ""
                                : " (" + absl::StatusCodeToString(
                                             static_cast<absl::StatusCode>(p.code())) + ")");
  std::cerr << std::endl;
}

namespace {
bool json_errors = false;
}  // namespace

void SetJsonErrors(bool json) { json_errors = json; }

int Fail(const absl::Status& status) {
  const std::vector<status::FieldViolation> fields = status::FieldViolationsOf(status);
  const std::vector<status::QuotaViolation> quotas = status::QuotaViolationsOf(status);
  if (json_errors) {
    nlohmann::ordered_json error = {{"code", absl::StatusCodeToString(status.code())},
                                    {"message", std::string(status.message())}};
    if (!fields.empty()) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const auto& v : fields)
        list.push_back({{"field", v.field}, {"description", v.description}});
      error["field_violations"] = std::move(list);
    }
    if (!quotas.empty()) {
      nlohmann::ordered_json list = nlohmann::ordered_json::array();
      for (const auto& v : quotas)
        list.push_back({{"subject", v.subject}, {"description", v.description}});
      error["quota_violations"] = std::move(list);
    }
    std::cerr << error.dump() << std::endl;
  } else {
    std::cerr << "clearflow: " << absl::StatusCodeToString(status.code()) << ": "
              << status.message() << std::endl;
    for (const auto& v : fields) std::cerr << "  " << v.field << ": " << v.description << "\n";
    for (const auto& v : quotas)
      std::cerr << "  limit " << v.subject << ": " << v.description << "\n";
    std::cerr << std::flush;
  }
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kOutOfRange: return 2;
    case absl::StatusCode::kNotFound: return 3;
    default: return 1;
  }
}

absl::StatusOr<std::vector<std::pair<double, double>>> ParseControlPoints(
    const std::string& points, const std::string& flag, const std::string& spec) {
  std::vector<std::pair<double, double>> out;
  for (const absl::string_view point : absl::StrSplit(points, ',')) {
    const std::vector<std::string> va = absl::StrSplit(point, '=');
    double value = 0, opacity = 0;
    if (va.size() != 2 || !absl::SimpleAtod(va[0], &value) || !absl::SimpleAtod(va[1], &opacity))
      return absl::InvalidArgumentError(absl::StrCat(flag, " '", spec, "': control point '", point,
                                                     "' is not VALUE=OPACITY"));
    out.emplace_back(value, opacity);
  }
  return out;
}

absl::Status WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return absl::NotFoundError("cannot write " + path + ": " + std::strerror(errno));
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) return absl::InternalError("short write to " + path);
  return absl::OkStatus();
}

}  // namespace clearflow::cli
