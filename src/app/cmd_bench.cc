// `ellitrack bench [--json] [--device NAME] [--batches 1,16,...] [--brute-force-batches 1,16] [--seconds S]`
#include <iostream>

#include "app/commands.h"
#include "engine/benchmark.h"

namespace ellitrack::app {

void AddBenchCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Benchmark the scoring engine (GPU engine and CPU twin)");
  struct Args {
    bool json = false;
    std::string device;
    engine::BenchmarkOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_flag("--json", args->json, "Print the figures as JSON");
  cmd->add_option("--device", args->device, "Vulkan device name substring (else ELLITRACK_DEVICE, else default)");
  AddNumberList(cmd, "--batches", args->options.batch_sizes, "Batch sizes", 1, 1 << 20);
  AddNumberList(cmd, "--brute-force-batches", args->options.brute_force_batch_sizes,
                "Batch sizes also timed without culling (the coverage tests' own rate; 0: none)", 0, 1 << 20);
  cmd->add_option("--seconds", args->options.min_seconds, "Minimum seconds timed per configuration")
      ->check(FiniteRange(0.0, 3600.0));
  cmd->add_option("--width", args->options.width, "Image width, pixels")->check(CLI::Range(8, 16384));
  cmd->add_option("--height", args->options.height, "Image height, pixels")->check(CLI::Range(8, 16384));
  cmd->add_option("--views", args->options.views, "Number of views")->check(CLI::Range(1, 64));
  cmd->add_flag("!--no-cpu", args->options.run_cpu, "Skip the CPU twin");
  cmd->callback([args] {
    engine::ContextOptions ctx_options;
    ctx_options.device_name = args->device;
    engine::VulkanContext context(ctx_options);
    const auto report = engine::RunBenchmark(context, args->options);
    if (args->json)
      std::cout << report.ToJson().dump(2) << "\n";
    else
      std::cout << report.ToText();
  });
}

}  // namespace ellitrack::app
