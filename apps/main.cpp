// jamscope: simulate powder spreading and analyse jamming and layers.
#include <csignal>
#include <iostream>

#include "apps/commands.hpp"
#include "sim/schema/errors.hpp"

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) would kill the process mid-write; ignored, the write
  // fails with EFBIG like a full disk, and the writers report it and keep what was flushed.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"jamscope: DEM of powder spreading, jamming and spread-layer analysis"};
  app.footer(
      "Examples:\n"
      "  jamscope run                       (simulate -> analyse -> report, the default case)\n"
      "  jamscope study --preset smoke --gaps 300e-6,600e-6 --bases rough,smooth --out study1\n"
      "  jamscope pool study1 --out study1-pooled       (the paper's claims tested over the cases)\n"
      "  jamscope demo --out demo-output\n"
      "  jamscope layer-image layer.jpg --pixel-size 5e-6 --out photo1   (a photo measured like a layer)\n"
      "  jamscope report jamscope-run       (rewrite a case or study report from its files)\n"
      "  jamscope repose heap.h5 --out heap-repose       (the angle of repose of a dump's heap)\n"
      "  jamscope repose --preset funnel --out funnel1   (the paper's funnel test, then its angle)\n"
      "  jamscope calibrate --vary rolling_friction=0.4:1.2:5 --jobs 2 --out cal   (angle over an input)\n"
      "  jamscope simulate --config docs/examples/two_particle_collision.toml --out run1\n"
      "Run 'jamscope COMMAND --help' for the options of each command.");
  app.require_subcommand(1);
  jam::app::add_simulate_command(app);
  jam::app::add_demo_command(app);
  jam::app::add_analyse_command(app);
  jam::app::add_run_command(app);
  jam::app::add_study_command(app);
  jam::app::add_import_command(app);
  jam::app::add_pool_command(app);
  jam::app::add_export_command(app);
  jam::app::add_layer_image_command(app);
  jam::app::add_report_command(app);
  jam::app::add_repose_command(app);
  jam::app::add_calibrate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const jam::Error& e) {
    std::cerr << "jamscope: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "jamscope: unexpected error: " << e.what() << "\n";
    return 3;
  }
  return 0;
}
