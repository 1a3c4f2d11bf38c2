"""python -m train <command> [args]: dispatch to the pronk training tools.

COMMANDS maps a name to "module:function"; the function takes argv without the subcommand
and returns an exit code.
  export   weights -> policy/<name>/ (ONNX + generated C)            (train/export.py)
  train    PPO or search-distill training into a run directory      (train/learn/runner.py)
  fit      = train --algo search-distill
  plot     landing error vs episodes PNG of a run                   (train/analysis/evaluate.py)
  jumps    one jump per row of a targets CSV -> results CSV
  eval     fixed-seed evaluation sets, per-distance-bin statistics, CSV + PNG plots
  zeroshot   the Go1 policy's task-space actions flown on the Aliengo (thesis 4.1.6)
  bench-env  environment throughput (episodes/s, 1 and 2 threads) vs the sim core alone
  bench-ray  the Ray backend vs the local pool (episodes/s, identical summaries) and a
             scale-out estimate                                  (train/analysis/bench_ray.py)
  polish   a final long regression onto a run's dataset (train/learn/polish.py)
  envelope   the physical jump envelope: per-target search with the check off  (train/analysis/envelope.py)
  region   feasible region of flat jumps: policy vs per-target search (train/analysis/region.py)
  warmstart  grid of targets solved by long CMA-ES -> .npz to seed the policy (train/learn/warmstart.py)
  hil-demo pronk_sim + pronk_fw over LCM in lockstep: one or more jumps (train/harness/hil.py)
  report   docs/results.md + figures: thesis scenarios, Go1 and Aliengo (train/analysis/report.py)
  robustness  docs/robustness.md + figure: the policy on a perturbed robot (train/analysis/robustness.py)
  render   MP4 / GIF of jumps (HIL log, in-process episode or the tour)  (train/analysis/render.py)
  hil-record  the firmware inputs of a HIL jump as a replay recording (.pkr, tests/timing)
"""

import importlib
import sys

COMMANDS = {
    "export": "train.export:main_export",
    "train": "train.learn.runner:main_train",
    "fit": "train.learn.runner:main_fit",
    "plot": "train.analysis.evaluate:main_plot",
    "jumps": "train.analysis.evaluate:main_jumps",
    "eval": "train.analysis.evaluate:main_eval",
    "warmstart": "train.learn.warmstart:main_warmstart",
    "region": "train.analysis.region:main_region",
    "envelope": "train.analysis.envelope:main_envelope",
    "polish": "train.learn.polish:main_polish",
    "bench-env": "train.analysis.bench_env:main_bench",
    "bench-ray": "train.analysis.bench_ray:main_bench_ray",
    "zeroshot": "train.analysis.zeroshot:main_zeroshot",
    "hil-demo": "train.harness.hil:main_hil_demo",
    "hil-record": "train.harness.hil:main_record",
    "render": "train.analysis.render:main_render",
    "report": "train.analysis.report:main_report",
    "robustness": "train.analysis.robustness:main_robustness",
}


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help") or argv[0] not in COMMANDS:
        print("usage: python -m train {%s} [args]" % ",".join(sorted(COMMANDS)), file=sys.stderr)
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    mod, fn = COMMANDS[argv[0]].split(":")
    return int(getattr(importlib.import_module(mod), fn)(argv[1:]) or 0)


if __name__ == "__main__":
    sys.exit(main())
