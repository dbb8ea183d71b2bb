"""``detector train``: the paper's recipe from a config file, with --resume and --init."""

from __future__ import annotations

import argparse

from detector.cli import project_file
from detector.config import load_config
from detector.training.config import TrainConfig

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:
    """Add ``train`` to the ``detector`` command."""
    p = sub.add_parser(
        "train",
        help="train SegNet (the paper's recipe by default; runs under torchrun for several GPUs)",
        description="Train SegNet on crops from the simulator's training suite and/or a user's labelled "
        "frames. Writes OUT/checkpoint.pt every epoch, OUT/weights.pt, OUT/log.csv and PNG curves.",
    )
    p.add_argument("--config", default=project_file("configs/train/paper.yaml"), help="training config (YAML)")
    p.add_argument("--out", required=True, help="run directory (created)")
    p.add_argument("--resume", action="store_true", help="continue from OUT/checkpoint.pt")
    p.add_argument("--init", default=None, help="start from these weights (fine-tuning), e.g. the shipped ones")
    p.add_argument("--user-data", default=None, help="folder of the user's labelled frames (overrides data.user_data)")
    p.add_argument("--epochs", type=int, default=None, help="override optim.epochs")
    p.add_argument("--negatives", default=None, help="folder of real aircraft-free clutter frames with index.json "
                   "(e.g. ../shared/real-backgrounds); overrides data.negatives_dir")
    p.set_defaults(func=_train)


def _train(args: argparse.Namespace) -> int:
    from detector.training.loop import main

    overrides: dict = {}
    if args.user_data is not None:
        overrides.setdefault("data", {})["user_data"] = args.user_data
    if args.negatives is not None:
        overrides.setdefault("data", {})["negatives_dir"] = args.negatives
    if args.epochs is not None:
        overrides.setdefault("optim", {})["epochs"] = args.epochs
    cfg = load_config(args.config, TrainConfig, overrides=overrides)
    if args.init == "shipped":
        from detector.weights import shipped_weights

        path = shipped_weights("segnet64" if cfg.model.width == 64 else "fast")
        args.init = str(path) if path else None
    from detector.cli import output_path

    output_path("--out", args.out, folder=True)
    final = main(cfg, args.out, resume=args.resume, init=args.init, config_file=args.config)
    print(f"train: weights written to {final}")
    return 0
