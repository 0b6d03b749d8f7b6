#!/usr/bin/env python3
"""The reference's outputs for the shipped trained weights on held-out SUMO pairs, for jam's
golden test of those weights (`tests/data/sumo_trained.safetensors`).

    python training/golden.py --reference ../JAM --weights weights/jam_sumo_f16.safetensors \
        --pairs data/sumo/pairs/test --rows 12 --out tests/data/sumo_trained.safetensors

Runs the reference's own model (`model.JAM`, imported from the checkout unchanged) with the
weights upcast to f32, on `--rows` pair files spread evenly over the sorted folder, and writes
the model inputs as the reference's DrivingData reads them, its outputs, the ground truth, and
in the metadata the pairs' joint minADE and minFDE at 8 s by these definitions:

- a pair's joint mode error at a step is the mean, over its two agents, of the distance between
  the mode's position and the ground truth (steps where an agent's ground truth is all zeros do
  not count for it);
- minADE: the smallest, over the modes, of the mean error over the 80 future steps;
- minFDE at 8 s: the smallest, over the modes, of the error at the last step (pairs whose two
  agents both have ground truth there);
- both averaged over the pairs.
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np
import torch
from safetensors.numpy import save_file
from safetensors.torch import load_file


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--reference", type=Path, required=True)
    p.add_argument("--weights", type=Path, required=True)
    p.add_argument("--pairs", type=Path, required=True)
    p.add_argument("--rows", type=int, default=12)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args()

    state = {k: v.float() if v.is_floating_point() else v
             for k, v in load_file(str(args.weights)).items()}
    layers = len({k.split(".")[3] for k in state if k.startswith("encoder.agent2map_attn.layers.")})
    marginal = state["decoder.pre_initial_stage.multi_modal_query_embedding.weight"].shape[0]
    joint = state["decoder.initial_stage.multi_modal_query_embedding.weight"].shape[0]
    sys.path.insert(0, str(args.reference.resolve()))
    from model.JAM import JAM  # the reference's model, unchanged
    torch.manual_seed(0)
    model = JAM(modalities=joint, class_query_topK=1, neighbors_to_predict=1, future_len=80,
                encoder_layers=layers, class_query_N=marginal)
    model.load_state_dict(state)
    model.eval()

    files = sorted(args.pairs.glob("*.npz"))
    chosen = [files[round(i * (len(files) - 1) / max(args.rows - 1, 1))] for i in range(args.rows)]
    rows = {k: [] for k in ["ego_state", "neighbors_state", "map_lanes", "map_crosswalks",
                            "ground_truth", "object_type"]}
    for f in chosen:
        d = np.load(f)
        rows["ego_state"].append(d["ego"][0])
        rows["neighbors_state"].append(np.concatenate([d["ego"][1][None], d["neighbors"]], 0))
        rows["map_lanes"].append(d["map_lanes"][:, :, :200:2])
        rows["map_crosswalks"].append(d["map_crosswalks"][:, :, :100:2])
        rows["ground_truth"].append(d["gt_future_states"])
        rows["object_type"].append(d["object_type"].astype(np.int64))
    arrays = {k: np.ascontiguousarray(np.stack(v)) for k, v in rows.items()}
    inputs = {k: torch.from_numpy(arrays[k]).float()
              for k in ["ego_state", "neighbors_state", "map_lanes", "map_crosswalks"]}
    with torch.no_grad():
        out = model(inputs)
    outputs = {
        "out.joint_interactions": out["joint_interactions"].numpy(),
        "out.joint_scores": out["joint_scores"].numpy(),
        "out.marginal_scores": out["marginal_scores"].numpy(),
        "out.joint_probs": torch.softmax(out["joint_scores"].sum(1), -1).numpy(),
    }

    traj = outputs["out.joint_interactions"][..., :2]  # [B, 2, M, T, 2]
    gt = arrays["ground_truth"][..., :2]  # [B, 2, T, 2]
    valid = gt.sum(-1) != 0  # [B, 2, T]
    err = np.linalg.norm(traj - gt[:, :, None], axis=-1)  # [B, 2, M, T]
    per_step = (err * valid[:, :, None]).sum(1) / np.maximum(valid.sum(1)[:, None], 1)  # [B, M, T]
    any_valid = valid.any(1)  # [B, T]
    ade = (per_step * any_valid[:, None]).sum(-1) / np.maximum(any_valid.sum(-1)[:, None], 1)
    end = valid[:, :, -1].all(1)
    min_ade = float(ade.min(-1).mean())
    min_fde = float(per_step[end, :, -1].min(-1).mean())

    tensors = {**{k: v.astype(np.float32) if v.dtype != np.int64 else v for k, v in arrays.items()},
               **{k: v.astype(np.float32) for k, v in outputs.items()}}
    meta = {
        "reference": "LinFunster/JAM (model/JAM.py, unchanged), torch " + torch.__version__,
        "weights": f"{args.weights.name} (f16, upcast to f32)",
        "rows": json.dumps([f.stem for f in chosen]),
        "min_ade": repr(min_ade),
        "min_fde_8s": repr(min_fde),
        "pairs_with_final_step": str(int(end.sum())),
    }
    save_file(tensors, str(args.out), metadata=meta)
    print(json.dumps(meta, indent=2))


if __name__ == "__main__":
    main()
