#!/usr/bin/env python3
"""Trains JAM with the reference's own PyTorch model and loss on `jam preprocess` pair files.

The reference (github.com/LinFunster/JAM) is not part of this repository: pass a checkout of it
with --reference. Its model (`model.JAM`), its dataset reader (`DrivingData`) and its loss
(`jam_loss`) are imported from there unchanged. Its utilities module imports TensorFlow and the
Waymo metrics ops at the top, for validation metrics that this script does not use, so empty
stand-ins for those modules are registered before the import; and its loss moves its intention
points with `.cuda()`, which on a machine without CUDA is made to mean "the training device".

    python training/train.py --reference ../JAM --train data/sumo/pairs/train \
        --valid data/sumo/pairs/valid --out runs/sumo --minutes 80

Every --checkpoint-minutes, and at the end, it writes under --out:
    last.pth            model, optimizer, step and data order, for --resume
    model.pth           the model's state dict in the reference's checkpoint layout
                        (`model_states`), for `jam export-weights`
    train_log.csv       step, epoch, loss and the reference's ADE/FDE, every --log-every steps
    valid_log.csv       the validation loss and joint minADE/minFDE at 8 s at each checkpoint
    config.json         the model configuration and the arguments

--resume continues a run exactly where it stopped (same data order); --init starts a new run
(new optimizer) from weights that jam exported or loads (safetensors, f16 or f32).
"""
import argparse
import csv
import json
import math
import os
import sys
import time
import types
from pathlib import Path

import numpy as np
import torch
from torch.utils.data import DataLoader


def import_reference(checkout: Path):
    """The reference's model, dataset and loss, imported from its checkout unchanged."""
    names = ["tensorflow", "waymo_open_dataset", "waymo_open_dataset.metrics",
             "waymo_open_dataset.metrics.ops", "waymo_open_dataset.metrics.python",
             "waymo_open_dataset.protos", "google", "google.protobuf"]
    stand_ins = {name: types.ModuleType(name) for name in names if name not in sys.modules}
    for parent, children in {
        "waymo_open_dataset.metrics.ops": ["py_metrics_ops"],
        "waymo_open_dataset.metrics.python": ["config_util_py"],
        "waymo_open_dataset.protos": ["motion_metrics_pb2"],
        "google.protobuf": ["text_format"],
    }.items():
        for child in children:
            setattr(stand_ins.get(parent, sys.modules.get(parent)), child, types.ModuleType(child))
    sys.modules.update(stand_ins)
    sys.path.insert(0, str(checkout))
    try:
        from model.JAM import JAM
        from utils.inter_pred_utils import DrivingData, jam_loss, motion_metrics
    finally:
        # gone again, so that nothing else (torch's compiler looks modules up) sees them
        for name in stand_ins:
            del sys.modules[name]
    return JAM, DrivingData, jam_loss, motion_metrics


def joint_min_errors(outputs, ego_future, neighbor_future):
    """Joint minADE and minFDE at 8 s over the stage-2 modes (both agents' mean, valid steps)."""
    trajs = outputs["joint_interactions"][..., :2]  # [B, 2, M, T, 2]
    gt = torch.stack([ego_future, neighbor_future], dim=1)[..., :2]  # [B, 2, T, 2]
    valid = torch.ne(gt.sum(-1), 0).float()  # [B, 2, T]
    dist = torch.norm(trajs - gt[:, :, None], dim=-1)  # [B, 2, M, T]
    ade = (dist * valid[:, :, None]).sum(-1) / valid[:, :, None].sum(-1).clamp(min=1)
    fde_valid = valid[:, :, -1]  # [B, 2]
    fde = dist[..., -1]
    ade_joint = ade.mean(1).min(-1).values  # [B]
    both_end = (fde_valid.min(1).values > 0)
    fde_joint = fde.mean(1).min(-1).values
    return ade_joint.sum().item(), fde_joint[both_end].sum().item(), len(ade_joint), int(both_end.sum())


def load_init(model, path: Path):
    """Weights exported by jam (safetensors) or a reference checkpoint, into `model`."""
    if path.suffix == ".safetensors":
        from safetensors.torch import load_file
        state = {k: v.float() for k, v in load_file(str(path)).items()}
    else:
        state = torch.load(path, map_location="cpu")
        state = state.get("model_states", state)
    missing, unexpected = model.load_state_dict(state, strict=False)
    # jam's files carry only the model's parameters and buffers, so nothing may be missing
    if missing or unexpected:
        raise SystemExit(f"{path}: missing {missing[:5]}, unexpected {unexpected[:5]}")


def main():
    p = argparse.ArgumentParser(description="Train JAM (reference PyTorch code) on pair files")
    p.add_argument("--reference", type=Path, required=True, help="checkout of LinFunster/JAM")
    p.add_argument("--train", type=Path, required=True, help="folder of training .npz pairs")
    p.add_argument("--valid", type=Path, required=True, help="folder of validation .npz pairs")
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--encoder-layers", type=int, default=2)
    p.add_argument("--class-query-n", type=int, default=64,
                   help="the reference's loss assigns its 64 intention points to these queries")
    p.add_argument("--class-query-topk", type=int, default=1)
    p.add_argument("--modalities", type=int, default=6)
    p.add_argument("--batch-size", type=int, default=16)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--weight-decay", type=float, default=0.01)
    p.add_argument("--warmup-steps", type=int, default=200)
    p.add_argument("--schedule", choices=["cosine", "constant"], default="cosine",
                   help="cosine: the learning rate falls to 0 over --minutes of training")
    p.add_argument("--minutes", type=float, default=80, help="stop after this much training")
    p.add_argument("--max-steps", type=int, default=0, help="also stop after this many steps")
    p.add_argument("--checkpoint-minutes", type=float, default=10)
    p.add_argument("--valid-batches", type=int, default=40,
                   help="validate on this many batches, spread evenly over the validation pairs")
    p.add_argument("--log-every", type=int, default=20)
    p.add_argument("--threads", type=int, default=0, help="torch threads (0: the cores)")
    p.add_argument("--seed", type=int, default=3407)
    p.add_argument("--resume", action="store_true", help="continue from --out/last.pth")
    p.add_argument("--init", type=Path, help="start from these weights (safetensors or .pth)")
    args = p.parse_args()

    reference = args.reference.resolve()
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    train_dir, valid_dir = args.train.resolve(), args.valid.resolve()
    if args.threads:
        torch.set_num_threads(args.threads)
    device = torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if device.type == "cpu":
        torch.Tensor.cuda = lambda self, *a, **k: self  # the reference's loss calls .cuda()

    JAM, DrivingData, jam_loss, motion_metrics = import_reference(reference)
    os.chdir(reference)  # the loss reads its intention points from a path relative to it

    torch.manual_seed(args.seed)
    np.random.seed(args.seed)
    model = JAM(modalities=args.modalities, class_query_topK=args.class_query_topk,
                neighbors_to_predict=1, future_len=80, encoder_layers=args.encoder_layers,
                class_query_N=args.class_query_n).to(device)
    optimizer = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    parameters = sum(p.numel() for p in model.parameters())

    def pairs(folder):
        data = DrivingData(str(folder / "*.npz"))
        data.data_list.sort()  # glob order is the file system's: sort, so seeds mean something
        return data

    train_set = pairs(train_dir)
    if not len(train_set):
        raise SystemExit(f"no training pairs in {train_dir}")

    step, epoch, position, elapsed = 0, 0, 0, 0.0
    budget = args.minutes * 60
    if args.resume:
        state = torch.load(out / "last.pth", map_location="cpu", weights_only=False)
        model.load_state_dict(state["model_states"])
        optimizer.load_state_dict(state["optim_states"])
        step, epoch, position, elapsed = state["step"], state["epoch"], state["position"], state["elapsed_s"]
    elif args.init:
        load_init(model, args.init.resolve())

    config = {"encoder_layers": args.encoder_layers, "class_query_N": args.class_query_n,
              "class_query_topK": args.class_query_topk, "modalities": args.modalities,
              "future_len": 80, "neighbors_to_predict": 1, "parameters": parameters,
              "train_pairs": len(train_set),
              "torch": torch.__version__, "device": str(device),
              "threads": torch.get_num_threads(), "args": {k: str(v) for k, v in vars(args).items()}}
    (out / "config.json").write_text(json.dumps(config, indent=2) + "\n")
    print(json.dumps(config), flush=True)

    def order(ep):
        g = torch.Generator().manual_seed(args.seed + ep)
        return torch.randperm(len(train_set), generator=g).tolist()

    def batches(ep, start):
        idx = order(ep)[start:]
        subset = torch.utils.data.Subset(train_set, idx)
        return DataLoader(subset, batch_size=args.batch_size, shuffle=False, num_workers=1,
                          drop_last=True)

    def learning_rate(step, elapsed):
        warm = min(1.0, (step + 1) / max(args.warmup_steps, 1))
        if args.schedule == "constant":
            return args.lr * warm
        return args.lr * warm * 0.5 * (1 + math.cos(math.pi * min(elapsed / budget, 1.0)))

    def inputs_of(batch):
        return {"ego_state": batch[0].float().to(device),
                "neighbors_state": batch[1].float().to(device),
                "map_lanes": batch[2].float().to(device),
                "map_crosswalks": batch[3].float().to(device)}

    def validate():
        # read at each checkpoint, so that training may start while the validation data is made
        valid_set = pairs(valid_dir)
        if not len(valid_set):
            raise SystemExit(f"no validation pairs in {valid_dir}")
        model.eval()
        n = min(len(valid_set), args.valid_batches * args.batch_size)
        spread = [round(i * (len(valid_set) - 1) / max(n - 1, 1)) for i in range(n)]
        loader = DataLoader(torch.utils.data.Subset(valid_set, spread), batch_size=args.batch_size,
                            shuffle=False, num_workers=1)
        losses, ade, fde, n_ade, n_fde = [], 0.0, 0.0, 0, 0
        with torch.no_grad():
            for batch in loader:
                outputs = model(inputs_of(batch))
                ego_f, nb_f = batch[4].float().to(device), batch[5].float().to(device)
                loss, _ = jam_loss(outputs, ego_f, nb_f, args.class_query_n)
                losses.append(loss.item())
                a, f, na, nf = joint_min_errors(outputs, ego_f, nb_f)
                ade, fde, n_ade, n_fde = ade + a, fde + f, n_ade + na, n_fde + nf
        model.train()
        return float(np.mean(losses)), ade / max(n_ade, 1), fde / max(n_fde, 1)

    def save():
        torch.save({"model_states": model.state_dict(), "optim_states": optimizer.state_dict(),
                    "step": step, "epoch": epoch, "position": position, "elapsed_s": elapsed},
                   out / "last.pth.tmp")
        os.replace(out / "last.pth.tmp", out / "last.pth")
        torch.save({"model_states": model.state_dict()}, out / "model.pth.tmp")
        os.replace(out / "model.pth.tmp", out / "model.pth")
        v_loss, v_ade, v_fde = validate()
        new = not (out / "valid_log.csv").exists()
        with open(out / "valid_log.csv", "a", newline="") as f:
            w = csv.writer(f)
            if new:
                w.writerow(["step", "epoch", "elapsed_s", "valid_loss", "joint_minADE", "joint_minFDE_8s"])
            w.writerow([step, epoch, round(elapsed, 1), round(v_loss, 4), round(v_ade, 4), round(v_fde, 4)])
        print(f"checkpoint step {step} epoch {epoch}: valid loss {v_loss:.4f} "
              f"joint minADE {v_ade:.3f} m, minFDE@8s {v_fde:.3f} m", flush=True)

    new_log = not (out / "train_log.csv").exists() or not args.resume
    log = open(out / "train_log.csv", "a" if args.resume else "w", newline="")
    writer = csv.writer(log)
    if new_log:
        writer.writerow(["step", "epoch", "elapsed_s", "loss", "ade", "fde", "neighbor_ade",
                         "neighbor_fde", "pairs_per_s", "lr"])
    model.train()
    last_checkpoint = elapsed
    window, window_start, window_pairs = [], time.time(), 0
    done = False
    tick = time.time()
    while not done:
        for batch in batches(epoch, position):
            for group in optimizer.param_groups:
                group["lr"] = learning_rate(step, elapsed)
            outputs = model(inputs_of(batch))
            ego_f, nb_f = batch[4].float().to(device), batch[5].float().to(device)
            optimizer.zero_grad()
            loss, future = jam_loss(outputs, ego_f, nb_f, args.class_query_n)
            if not math.isfinite(loss.item()):
                raise SystemExit(f"step {step}: the loss is {loss.item()}")
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), 5)
            optimizer.step()
            metrics = motion_metrics(future[0], ego_f, nb_f)
            step += 1
            position += args.batch_size
            now = time.time()
            elapsed, tick = elapsed + (now - tick), now
            window.append([loss.item(), *metrics])
            window_pairs += args.batch_size
            if step % args.log_every == 0:
                rate = window_pairs / (time.time() - window_start)
                mean = np.mean(window, axis=0)
                writer.writerow([step, epoch, round(elapsed, 1), *[round(float(x), 4) for x in mean],
                                 round(rate, 2), f"{optimizer.param_groups[0]['lr']:.3g}"])
                log.flush()
                print(f"step {step} epoch {epoch} {elapsed / 60:.1f} min: loss {mean[0]:.3f} "
                      f"ADE {mean[1]:.2f} FDE {mean[2]:.2f} ({rate:.1f} pairs/s)", flush=True)
                window, window_start, window_pairs = [], time.time(), 0
            if elapsed - last_checkpoint >= args.checkpoint_minutes * 60:
                save()
                last_checkpoint, tick = elapsed, time.time()
            if elapsed >= budget or (args.max_steps and step >= args.max_steps):
                done = True
                break
        else:
            epoch, position = epoch + 1, 0
    save()
    log.close()


if __name__ == "__main__":
    main()
