#!/usr/bin/python3
"""Plans the chair for a few seeds, validates every plan and plots the anytime traces.

Run from the repository root with the module of a build:
  PYTHONPATH=build/python /usr/bin/python3 examples/python/plan_chair.py [--out traces.png]
"""

import argparse

import tenon


def plan_seeds(problem, domains, seeds):
    """One plan per seed, each stopped at the chair's optimum of one regrasp."""
    plans = {}
    for seed in seeds:
        plan = tenon.plan(problem, domains=domains, seed=seed, target_regrasps=1)
        violations = tenon.validate(problem, plan)
        assert not violations, violations
        print(f"seed {seed}: {plan.regrasps} regrasps, {plan.transfers} of "
              f"{plan.potential_transfers} transfers in {plan.seconds:.2f} s")
        plans[seed] = plan
    return plans


def plot_traces(plans, path):
    import matplotlib
    matplotlib.use("Agg")  # no display needed
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(6, 3.5))
    for seed, plan in plans.items():
        seconds = [point.seconds for point in plan.trace]
        regrasps = [point.regrasps for point in plan.trace]
        axes.step(seconds, regrasps, where="post", label=f"seed {seed}")
    axes.set_xlabel("planning time (s)")
    axes.set_ylabel("regrasps of the best plan")
    axes.legend()
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    print(f"traces drawn in {path}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problem", default="examples/chair.yaml")
    parser.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    parser.add_argument("--out", default="chair-traces.png")
    arguments = parser.parse_args()
    problem = tenon.load_problem(arguments.problem)
    domains = problem.build_domains()  # once, for every seed
    print(f"{problem}: {domains.total_values} configurations")
    plot_traces(plan_seeds(problem, domains, arguments.seeds), arguments.out)


if __name__ == "__main__":
    main()
