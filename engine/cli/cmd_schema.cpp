// `guideway schema --json` (hidden): the parameter catalogue as JSON, the one source that
// schemas/make_job_schema.py builds schemas/job.schema.json from. Also the shared job options
// (--max-cases, --max-memory, --units) of the commands that read a job.
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "guideway/errors.h"
#include "guideway/params.h"
#include "guideway/study.h"

namespace guideway::cli {

double parse_bytes(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(v) || v <= 0)
    throw UsageError("--max-memory: expected a size such as \"32 GB\" or \"500 MB\", got \"" + text + "\"");
  std::string unit;
  for (const char* c = end; *c; ++c)
    if (!std::isspace(static_cast<unsigned char>(*c))) unit += static_cast<char>(std::toupper(*c));
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "KB" || unit == "K") scale = 1e3;
  else if (unit == "MB" || unit == "M") scale = 1e6;
  else if (unit == "GB" || unit == "G") scale = 1e9;
  else if (unit == "TB" || unit == "T") scale = 1e12;
  else if (unit == "KIB") scale = 1024.0;
  else if (unit == "MIB") scale = 1024.0 * 1024;
  else if (unit == "GIB") scale = 1024.0 * 1024 * 1024;
  else if (unit == "TIB") scale = 1024.0 * 1024 * 1024 * 1024;
  else
    throw UsageError("--max-memory: unknown unit \"" + unit + "\" in \"" + text +
                     "\"; use B, kB, MB, GB, TB (or KiB, MiB, GiB, TiB)");
  return v * scale;
}

JobLimits JobOptions::limits() const {
  JobLimits l;
  l.max_cases = max_cases;
  if (!max_memory.empty()) l.max_memory = parse_bytes(max_memory);
  return l;
}

void add_job_options(CLI::App* sub, JobOptions& options, bool with_us) {
  sub->add_option("--max-cases", options.max_cases,
                  "refuse a job of more cases than this (default 10000000)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 62));
  sub->add_option("--max-memory", options.max_memory,
                  "refuse a job whose estimated memory exceeds this (default 16 GB)");
  if (with_us)
    sub->add_option("--units", options.units,
                    "si: bare numbers for dimensional keys are SI, and values are shown in SI; "
                    "us: values shown in US customary units")
        ->check(CLI::IsMember({"si", "us"}));
  else
    sub->add_option("--units", options.units,
                    "si: bare numbers for dimensional keys are read as SI")
        ->check(CLI::IsMember({"si"}));
}

CLI::App* add_schema_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand("schema", "The parameter catalogue as JSON (for schemas/)");
  sub->group("");  // hidden from --help: a tool for the build, not for users
  auto json = std::make_shared<bool>(false);
  sub->add_flag("--json", *json, "print the catalogue as one JSON object")->required();
  action = [] {
    // {"catalogue": <params.h catalogue_json>, "outputs": {"response": [...], "design": [...]}}
    std::cout << "{\"catalogue\": " << catalogue_json() << ", \"outputs\": {";
    const char* studies[] = {"response", "design"};
    for (int s = 0; s < 2; ++s) {
      std::cout << (s ? ", " : "") << "\"" << studies[s] << "\": [";
      bool first = true;
      for (const OutputInfo& o : outputs_for(studies[s])) {
        std::cout << (first ? "" : ", ") << "\"" << o.name << "\"";
        first = false;
      }
      std::cout << "]";
    }
    std::cout << "}}\n";
    return kExitOk;
  };
  return sub;
}

}  // namespace guideway::cli
