#include <exception>
#include <iostream>

#include "core/common/error.hpp"
#include "tools/cli/commands.hpp"

int main(int argc, char** argv) {
    CLI::App app{"blindnav: offline tools of the blindnav navigation aid"};
    app.require_subcommand(1);
    blindnav::cli::add_eval_command(app);
    blindnav::cli::add_sim_command(app);
    blindnav::cli::add_record_command(app);
    blindnav::cli::add_verify_command(app);
    blindnav::cli::add_navigate_command(app);
    blindnav::cli::add_detect_command(app);
    blindnav::cli::add_scale_command(app);
    blindnav::cli::add_trial_command(app);
    blindnav::cli::add_control_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const blindnav::Error& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "error: " << e.what() << "\n";
        return 2;
    }
    return 0;
}
