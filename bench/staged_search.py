"""Experiment (not the product's search): a hand specification searched grasp by grasp.

Stage k searches the free parameters of grasp k on the specification cut to grasps 0..k,
the earlier grasps' values fixed at their stages' best; then every grasp together, by the
compass polish from the staged values. Measured on the MLab specification with palm
radius 2.25 in and the enveloping elevation free [20, 34] (session 10's note): the
one-shot search fails there. Run: python bench/staged_search.py SPEC.yaml [--stage 50]
[--final 80] [--jobs 2].
"""

from __future__ import annotations

import argparse
import copy
import time

import yaml

from shapecli.app.search import Evaluator, SearchResult, Stop, _polish, run_search, screen
from shapecli.config.search import parse_search_space


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("spec")
    parser.add_argument("--stage", type=int, default=50, help="candidates per grasp stage")
    parser.add_argument("--final", type=int, default=80, help="candidates of the final polish")
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    text = open(args.spec).read()
    full = parse_search_space(text, args.spec)
    data = yaml.safe_load(text)
    grasp = {p.path: p.path[2] if p.path[:2] == ("hand", "grasps") else -1 for p in full.parameters}
    fixed: dict = {}
    started = time.perf_counter()
    with Evaluator(full, args.jobs) as evaluator:

        def batches(space):
            return lambda xs: evaluator.pool.map(screen, [space] * len(xs), xs)

        for g in sorted(set(grasp.values())):
            cut = copy.deepcopy(data)
            for path, value in fixed.items():
                node = cut
                for key in path[:-1]:
                    node = node[key]
                node[path[-1]] = value
            cut["hand"]["grasps"] = cut["hand"]["grasps"][: g + 1]
            stage = parse_search_space(yaml.safe_dump(cut, sort_keys=False), args.spec)
            result = run_search(stage, lambda xs, s=stage: list(batches(s)(xs)), budget=args.stage)
            best = result.best
            fixed.update({p.path: v for p, v in zip(stage.parameters, best.values, strict=True)})
            print(
                f"grasp {g}: {len(result.evaluations)} candidates, best {best.objective:.4g} "
                f"({'passes' if best.passed else 'fails'}), "
                f"{time.perf_counter() - started:.0f} s",
                flush=True,
            )
        result = SearchResult()
        x = tuple(fixed[p.path] for p in full.parameters)
        result.evaluations.extend(batches(full)([x]))

        def run_batch(xs):
            room = args.final - len(result.evaluations)
            if room <= 0:
                raise Stop("budget")
            out = list(batches(full)(xs[:room]))
            result.evaluations.extend(out)
            return out

        try:
            _polish(full.bounds, run_batch, result, lambda: None)
        except Stop:
            pass
    best = result.best
    print(
        f"all grasps: {len(result.evaluations)} candidates, best {best.objective:.4g} "
        f"({'passes' if best.passed else 'fails: ' + '; '.join(best.failures[:1])}) at "
        f"{[round(v, 4) for v in best.values]}, {time.perf_counter() - started:.0f} s"
    )
    return 0 if best.passed else 1


if __name__ == "__main__":
    raise SystemExit(main())
