"""The command line the single-scenario examples share: a scenario and an optional duration."""
import argparse


def load_example_scenario(description):
    """Parses `[scenario] [--duration S]` and returns the scenario loaded with that duration."""
    import vfgrasp

    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("scenario", nargs="?", default="experiments/fig4.yaml")
    parser.add_argument("--duration", type=float,
                        help="simulated seconds (default: the scenario's duration_s)")
    args = parser.parse_args()
    overrides = {} if args.duration is None else {"duration_s": args.duration}
    return vfgrasp.load_scenario(args.scenario, overrides=overrides)
