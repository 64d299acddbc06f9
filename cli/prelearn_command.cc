// oilc prelearn build | predict | validate: the pre-learned knowledge database of Section 3.1.3
// (docs/prelearning.md).
#include <iostream>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/input_file.h"
#include "model/errors.h"
#include "model/prelearn_config.h"
#include "reports/prelearn_report.h"
#include "sweeps/prelearn_build.h"

namespace oilc::cli {
namespace {

struct WalkOptions {
  std::string config;
  std::vector<std::string> sets;
};

void add_walk_options(CLI::App& app, WalkOptions& o) {
  app.add_option("--config", o.config, "YAML file of configuration keys (see `oilc keys`)");
  app.add_option("--set", o.sets, "KEY=VALUE, overrides the file; repeatable");
}

void apply(const WalkOptions& o, ParameterSet& p) {
  if (!o.config.empty()) load_yaml_file(p, o.config, "--config", true);
  for (const auto& s : o.sets) p.set_assignment(s);
}

}  // namespace

Action add_prelearn(CLI::App& app) {
  struct Opts {
    WalkOptions walk;
    std::string output, database, axes, samples;
    int extract = 1, threads = 0;
    bool quiet = false, json = false;
  };
  auto o = std::make_shared<Opts>();
  app.require_subcommand(1);
  CLI::App* build = app.add_subcommand(
      "build", "walk the sample set (Table A.2 unless --samples) with the learner and store Delta V (3.4)");
  add_walk_options(*build, o->walk);
  build->add_option("--output", o->output, "the database (JSON, docs/prelearning.md)")->required();
  build->add_option(
      "--axes", o->axes,
      "parameter vector theta as comma-separated configuration keys "
      "(default walking.t_ss,walking.t_ds,walking.step_length,walking.step_lateral,walking.turn_angle)");
  build->add_option("--samples", o->samples,
                    "YAML sample set: samples: [{label: NAME, KEY: VALUE, ...}, ...] (default: Table A.2; "
                    "docs/prelearning.md)");
  build
      ->add_option("--extract-iteration", o->extract,
                   "take Delta V at the start of this iteration (thesis: 1)")
      ->capture_default_str();
  build->add_option("--threads", o->threads, "worker threads (0 = all cores)")->capture_default_str();
  build->add_flag("--quiet", o->quiet, "no progress lines on stderr");
  CLI::App* predict =
      app.add_subcommand("predict", "Delta V(theta*) for a walk by k-NN (3.7)-(3.10), with the neighbours");
  add_walk_options(*predict, o->walk);
  predict->add_option("--database", o->database, "a database from `oilc prelearn build`")->required();
  predict->add_flag("--json", o->json, "print JSON (with every waypoint of Delta V)");
  CLI::App* validate = app.add_subcommand("validate", "leave-one-out: each sample predicted from the others");
  add_walk_options(*validate, o->walk);
  validate->add_option("--database", o->database, "a database from `oilc prelearn build`")->required();
  validate->add_flag("--json", o->json, "print JSON");

  return [o, build, predict]() {
    ParameterSet p;
    if (build->parsed()) {
      PrelearnBuildSpec spec;
      apply_thesis_prelearn_defaults(p);
      apply(o->walk, p);
      spec.conditions = p;
      if (!o->axes.empty()) spec.axes = split_prelearn_axes(o->axes);
      if (!o->samples.empty()) spec.samples = read_prelearn_samples(o->samples, "--samples");
      spec.extract_iteration = o->extract;
      spec.threads = o->threads;
      spec.progress = !o->quiet;
      resolve_output_path(o->output);
      refuse_output_over_input({o->output}, {o->samples, o->walk.config});
      const PrelearnDatabase db = build_prelearn_database(spec);
      const std::string text = prelearn_database_text(db);
      write_file_atomically(
          o->output, [&](std::ostream& os) { os << text; }, "--output");
      std::cout << "wrote " << db.samples.size() << " samples to " << o->output << "\n";
      return 0;
    }
    apply(o->walk, p);
    const PrelearnDatabase db = read_prelearn_database(o->database, "--database");
    const PrelearnQuery q = prelearn_query(p, db, o->database, "--database");
    if (predict->parsed()) {
      const PrelearnPrediction r = predict_from_file(db, q, o->database, "--database");
      if (o->json)
        std::cout << prelearn_prediction_json(db, q, r).dump(2) << "\n";
      else
        print_prelearn_prediction(std::cout, db, q, r);
      return 0;
    }
    std::vector<PrelearnValidationRow> rows;
    try {
      rows = validate_prelearn_database(db, q.k, q.distance, q.resampling);
    } catch (const InputError& e) {
      throw InputError("--database", "'" + o->database + "': field " + e.what());
    }
    if (o->json)
      std::cout << prelearn_validation_json(db, q, rows).dump(2) << "\n";
    else
      print_prelearn_validation(std::cout, db, q, rows);
    return 0;
  };
}

}  // namespace oilc::cli
