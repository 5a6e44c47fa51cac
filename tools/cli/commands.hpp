#pragma once
// Each subcommand registers its options on the shared CLI11 app and runs when chosen.
// CLI11 (Debian's libcli11-dev): subcommands, typed options and --help without hand-written parsing.

#include <CLI/CLI.hpp>

namespace blindnav::cli {

void add_eval_command(CLI::App& app);
void add_eval_routes(CLI::App* eval);     // `eval routes`, under the eval command
void add_eval_sequences(CLI::App* eval);  // `eval sequences`, under the eval command
void add_sim_command(CLI::App& app);
void add_record_command(CLI::App& app);
void add_verify_command(CLI::App& app);
void add_navigate_command(CLI::App& app);
void add_detect_command(CLI::App& app);
void add_control_command(CLI::App& app);
void add_scale_command(CLI::App& app);
void add_trial_command(CLI::App& app);

}  // namespace blindnav::cli
