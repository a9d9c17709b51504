// tether-log: the everyday questions of an LCM log. info (channels, events, bytes, rates, span,
// types), cut (a time window), filter (some channels), check (undecodable events, time going
// back, damage, captures missing against a session's capture index).
#include <CLI/CLI.hpp>
#include <iostream>

#include "logtool/log_check.h"
#include "logtool/log_copy.h"
#include "logtool/log_summary.h"

using namespace tether::logtool;

namespace {

struct Options {
  std::string in, out, regex, session_dir, prefix;
  double from_s = 0.0, to_s = 0.0, time_tolerance_s = 0.01;
  bool json = false, quiet = false;
};

void reportCopy(const char* verb, const Options& o, const CopyResult& r) {
  std::cerr << "tether-log " << verb << ": " << r.written << " of " << r.read << " events of "
            << o.in << " written to " << o.out;
  if (r.damaged_regions > 0) std::cerr << " (" << r.damaged_regions << " damaged stretches)";
  std::cerr << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tether-log: what a tether LCM log holds, parts of it, and what is wrong with it. Event "
      "times are the logger's (the time stamps of the log's events)."};
  app.require_subcommand(1);
  Options o;
  app.add_flag("-q,--quiet", o.quiet, "no progress on stderr");

  CLI::App* info = app.add_subcommand(
      "info", "channels, events, bytes, rates, time span and message types (by fingerprint)");
  info->add_option("log", o.in, "LCM log")->required();
  info->add_flag("--json", o.json, "one JSON object on stdout instead of the table");

  CLI::App* cut = app.add_subcommand("cut", "the events of a time window into a new log");
  cut->add_option("--from", o.from_s, "s after the first event, included")->capture_default_str();
  cut->add_option("--to", o.to_s, "s after the first event, excluded")->required();
  cut->add_option("in", o.in, "LCM log to read")->required();
  cut->add_option("out", o.out, "LCM log to write")->required();

  CLI::App* filter = app.add_subcommand("filter", "the events of some channels into a new log");
  filter
      ->add_option("--channels", o.regex,
                   "regular expression the whole channel name matches (as lcm-logplayer -c)")
      ->required();
  filter->add_option("in", o.in, "LCM log to read")->required();
  filter->add_option("out", o.out, "LCM log to write")->required();

  CLI::App* check = app.add_subcommand(
      "check",
      "undecodable or invalid events, time going back, damage; with --session, captures "
      "of the session's capture index missing from the log. Exit status 1 on a problem");
  check->add_option("log", o.in, "LCM log")->required();
  check->add_option("--session", o.session_dir,
                    "the session directory (captures/index.csv) the log belongs to");
  check->add_option("--prefix", o.prefix, "prefix of the session's channel names");
  check
      ->add_option("--time-tolerance", o.time_tolerance_s,
                   "s an event may be stamped before the latest one without a problem "
                   "(a logger's threads reorder a little)")
      ->capture_default_str();
  check->add_flag("--json", o.json, "one JSON object on stdout instead of text");

  CLI11_PARSE(app, argc, argv);
  const std::string verb = app.get_subcommands().front()->get_name();
  LogProgress progress(verb, !o.quiet);
  try {
    if (info->parsed()) {
      const LogSummary s = summarizeLog(o.in, progress.fn());
      std::cout << (o.json ? summaryJson(s).dump(2) + "\n" : summaryText(s));
    } else if (cut->parsed()) {
      reportCopy("cut", o, cutLog(o.in, o.out, o.from_s, o.to_s, progress.fn()));
    } else if (filter->parsed()) {
      reportCopy("filter", o, filterLog(o.in, o.out, o.regex, progress.fn()));
    } else if (check->parsed()) {
      const LogCheck c =
          checkLog(o.in, {o.session_dir, o.prefix, o.time_tolerance_s}, progress.fn());
      std::cout << (o.json ? checkJson(c).dump(2) + "\n" : checkText(c));
      return c.ok() ? 0 : 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "tether-log " << verb << ": " << e.what() << "\n";
    return 2;
  }
  return 0;
}
