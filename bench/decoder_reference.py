#!/usr/bin/python3
"""The decoder's training step in PyTorch eager: the peer of bench/bench_train_step.cc.

The SAME network, loss and step as libinteracttraj/src/model/{decoder,loss,mixture}.cc and
train::train(), module by module, with the same parameter names (so that a C++ model's weights
load here by name, every name and shape checked):

  map        MCG encoder: MLP 4 -> m -> 2m -> m (+ type and signal embeddings), 5 context-gating
             blocks Linear -> LayerNorm -> ReLU with running means of the features and of the
             max-pooled context; [features, context] -> [B, S, 2m]
  codes      E_V = MLP_V(PE(vehicle code)) + slot embedding, E_I = MLP_I(PE(interaction code))
  step 1     nn.TransformerDecoder (post-norm, GELU) over vehicles / interactions against the map,
             key padding masks on both sides
  step 2     E^_V = LayerNorm(E_V' + MHA(E_V', E_I', E_I'))
  heads      segment query / key MLPs and their scaled dot product, position / box / heading
             mixtures, speed, velocity heading, one trajectory MLP per trajectory type (index_select
             / index_copy), integrated over time
  loss       the terms of model/loss.cc (variant full) with LossWeights' defaults
  step       zero_grad, forward, loss (its value read), backward, clip_grad_norm_(1.0), AdamW
             (lr 3e-4, betas 0.9 / 0.999, eps 1e-8, weight decay 1e-4)

Debian's python3-torch (1.13.1) runs on the same libtorch as the C++ build, so the difference
between the two is the Python layer, not the kernels.

  /usr/bin/python3 bench/decoder_reference.py --threads 1 --steps 10 [--warmup 3] [--batch 16]
  /usr/bin/python3 bench/decoder_reference.py --threads 1 --serve [--warmup 3]
        (bench_train_step's interleaved mode: warms up, prints READY, then runs one timed step per
        "step" line on stdin, answering "RESULT step_s SECONDS"; "quit" prints the totals)
  /usr/bin/python3 bench/decoder_reference.py --check DIR     (written by bench_train_step)

Prints human-readable lines and "RESULT key value" lines that bench_train_step reads.
"""
import argparse
import math
import os
import resource
import sys
import time

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

VEHICLE_CODE_LENGTH = 10
INTERACTION_CODE_LENGTH = 10
NUM_TRAJECTORY_TYPES = 6
EGO_REGION = -1
MIN_LOG_SIGMA, MAX_LOG_SIGMA = -7.0, 5.0
GRAD_CLIP = 1.0
WEIGHTS = {"start_segment": 1.0, "position": 1.0, "heading": 1.0, "box": 1.0, "speed": 1.0,
           "velocity_heading": 1.0, "trajectory": 1.0, "trajectory_heading": 1.0,
           "trajectory_velocity": 0.1, "relative_distance": 1.0, "mode_classification": 0.1}


class Options:
    """The paper size (model::DecoderOptions' defaults), variant full."""
    d_model = 256
    map_dim = 128
    mcg_layers = 5
    num_layers = 2
    num_heads = 4
    fusion_heads = 8
    ffn_dim = 1024
    dropout = 0.1
    pe_dim = 32
    head_hidden = 512
    gmm_components = 5
    max_vehicles = 32
    future_steps = 49


# ---- decoder.cc ---------------------------------------------------------------------------------

def code_position_encoding(codes, features):
    k = torch.arange(features, dtype=torch.float32)
    dim_t = torch.pow(10000.0, 2.0 * torch.floor(k / 2.0) / float(features))
    y = codes.to(torch.float32).unsqueeze(-1) * (2.0 * math.pi) / dim_t  # [..., C, F]
    even = torch.remainder(torch.arange(features, dtype=torch.int64), 2) == 0
    pe = torch.where(even, torch.sin(y), torch.cos(y))
    return pe.reshape(*codes.shape[:-1], codes.shape[-1] * features)


class Mlp(nn.Module):
    """Linear -> LayerNorm -> ReLU between each pair of widths, a plain Linear at the end."""

    def __init__(self, widths):
        super().__init__()
        layers = []
        for i in range(len(widths) - 1):
            layers.append(nn.Linear(widths[i], widths[i + 1]))
            if i + 2 < len(widths):
                layers.append(nn.LayerNorm(widths[i + 1]))
                layers.append(nn.ReLU())
        self.layers = nn.Sequential(*layers)

    def forward(self, x):
        return self.layers(x)


class MapEncoder(nn.Module):
    def __init__(self, map_dim, layers):
        super().__init__()
        self.line = Mlp([4, map_dim, 2 * map_dim, map_dim])
        self.type = nn.Embedding(8, map_dim)
        self.signal = nn.Embedding(4, map_dim)
        self.blocks = nn.ModuleList(
            [nn.Sequential(nn.Linear(map_dim, map_dim), nn.LayerNorm(map_dim), nn.ReLU()) for _ in range(layers)])

    def forward(self, inp):
        valid = inp["segment_mask"].unsqueeze(-1)  # [B, S, 1]
        # "type" as in the C++ module's names; nn.Module.type() shadows the attribute
        e = self.line(inp["segments"]) + self._modules["type"](inp["segment_type"]) + self.signal(inp["segment_signal"])
        e = e * valid
        context = torch.ones(e.size(0), e.size(2), dtype=e.dtype)
        mean_e = mean_c = None
        for i, block in enumerate(self.blocks):
            h = block(e if i == 0 else mean_e) * (context if i == 0 else mean_c).unsqueeze(1)
            c = h.masked_fill(valid.logical_not(), -math.inf).amax(1)
            h = h * valid
            if i == 0:
                mean_e, mean_c = h, c
            else:
                mean_e = (mean_e * float(i) + h) / float(i + 1)
                mean_c = (mean_c * float(i) + c) / float(i + 1)
        return torch.cat([mean_e, mean_c.unsqueeze(1).expand_as(mean_e)], -1) * valid


def make_decoder(o):
    layer = nn.TransformerDecoderLayer(o.d_model, o.num_heads, dim_feedforward=o.ffn_dim, dropout=o.dropout,
                                       activation="gelu")
    return nn.TransformerDecoder(layer, o.num_layers)


def integrate(raw):
    return torch.cat([raw.narrow(-1, 0, 3).cumsum(-2), raw.narrow(-1, 3, 2)], -1)


class Decoder(nn.Module):
    def __init__(self, o):
        super().__init__()
        self.o = o
        D, hh, K, Fs = o.d_model, o.head_hidden, o.gmm_components, o.future_steps
        self.map = MapEncoder(o.map_dim, o.mcg_layers)
        self.vehicle_embed = Mlp([VEHICLE_CODE_LENGTH * o.pe_dim, D, D])
        self.slot = nn.Parameter(torch.randn(o.max_vehicles, D) * 0.02)
        self.vehicle_decoder = make_decoder(o)
        self.interaction_embed = Mlp([INTERACTION_CODE_LENGTH * o.pe_dim, D, D])
        self.interaction_decoder = make_decoder(o)
        self.fusion = nn.MultiheadAttention(D, o.fusion_heads, dropout=o.dropout)
        self.fusion_norm = nn.LayerNorm(D)
        self.segment_query = Mlp([D, hh, D])
        self.segment_key = Mlp([D, hh, D])
        self.position_head = Mlp([D, hh, K * 6])
        self.box_head = Mlp([D, hh, K * 6])
        self.heading_head = Mlp([D, hh, K * 3])
        self.speed_head = Mlp([D, hh, 1])
        self.velocity_heading_head = Mlp([D, hh, 1])
        self.trajectory_heads = nn.ModuleList([Mlp([D, hh, hh // 2, Fs * 5]) for _ in range(NUM_TRAJECTORY_TYPES)])

    def forward(self, inp):
        o = self.o
        B, N = inp["vehicle_code"].shape[:2]
        Fs, K = o.future_steps, o.gmm_components
        memory = self.map(inp)  # [B, S, D]
        seg_pad = inp["segment_mask"].logical_not()
        veh_pad = inp["vehicle_mask"].logical_not()
        mem_t = memory.transpose(0, 1)
        ev = self.vehicle_embed(code_position_encoding(inp["vehicle_code"], o.pe_dim))
        ev = ev + self.slot.narrow(0, 0, N).unsqueeze(0)
        ev = self.vehicle_decoder(ev.transpose(0, 1), mem_t, tgt_key_padding_mask=veh_pad,
                                  memory_key_padding_mask=seg_pad)
        ei = self.interaction_embed(code_position_encoding(inp["interaction_code"], o.pe_dim))
        ei = self.interaction_decoder(ei.transpose(0, 1), mem_t, tgt_key_padding_mask=veh_pad,
                                      memory_key_padding_mask=seg_pad)
        fused = self.fusion(ev, ei, ei, key_padding_mask=veh_pad, need_weights=False)[0]
        ev = self.fusion_norm(ev + fused)
        x = ev.transpose(0, 1).contiguous()  # [B, N, D]

        out = {}
        q, k = self.segment_query(x), self.segment_key(memory)
        logits = torch.bmm(q, k.transpose(1, 2)) / math.sqrt(float(o.d_model))
        out["segment_logits"] = logits.masked_fill(seg_pad.unsqueeze(1), -math.inf)
        out["position"] = self.position_head(x).view(B, N, K, 6)
        out["box"] = self.box_head(x).view(B, N, K, 6)
        out["heading"] = self.heading_head(x).view(B, N, K, 3)
        out["speed"] = self.speed_head(x).squeeze(-1)
        out["velocity_heading"] = self.velocity_heading_head(x).squeeze(-1)
        flat = x.view(B * N, o.d_model)
        types = inp["type"].reshape(B * N)
        raw = torch.zeros(B * N, Fs * 5, dtype=x.dtype)
        for r in range(NUM_TRAJECTORY_TYPES):
            idx = (types == r).nonzero().squeeze(1)
            if idx.numel() == 0:
                continue
            raw = raw.index_copy(0, idx, self.trajectory_heads[r](flat.index_select(0, idx)))
        out["future"] = integrate(raw.view(B, N, Fs, 5))
        return out


# ---- mixture.cc and loss.cc ---------------------------------------------------------------------

def log_sigma(t):
    return t.clamp(MIN_LOG_SIGMA, MAX_LOG_SIGMA)


def rho_of(raw):
    return torch.tanh(raw).clamp(-0.999, 0.999)


def gmm2d_log_prob(params, x):
    logit = params.select(-1, 0)
    mu1, mu2 = params.select(-1, 1), params.select(-1, 2)
    rho = rho_of(params.select(-1, 3))
    ls1, ls2 = log_sigma(params.select(-1, 4)), log_sigma(params.select(-1, 5))
    z1 = (x.select(-1, 0).unsqueeze(-1) - mu1) * torch.exp(-ls1)
    z2 = (x.select(-1, 1).unsqueeze(-1) - mu2) * torch.exp(-ls2)
    one_m = 1.0 - rho * rho
    log_n = (-math.log(2.0 * math.pi) - ls1 - ls2 - 0.5 * torch.log(one_m)
             - (z1 * z1 - 2.0 * rho * z1 * z2 + z2 * z2) / (2.0 * one_m))
    return torch.logsumexp(torch.log_softmax(logit, -1) + log_n, -1)


def gmm1d_log_prob(params, x):
    logit, mu, ls = params.select(-1, 0), params.select(-1, 1), log_sigma(params.select(-1, 2))
    z = (x.unsqueeze(-1) - mu) * torch.exp(-ls)
    log_n = -0.5 * math.log(2.0 * math.pi) - ls - 0.5 * z * z
    return torch.logsumexp(torch.log_softmax(logit, -1) + log_n, -1)


def wrap(a):
    return torch.atan2(torch.sin(a), torch.cos(a))


def masked_mean(v, mask):
    m = mask.to(v.dtype)
    return (v * m).sum() / m.sum().clamp_min(1.0)


def to_ego_frame(future, pose0):
    c, s = torch.cos(pose0.select(-1, 2)).unsqueeze(-1), torch.sin(pose0.select(-1, 2)).unsqueeze(-1)
    dx, dy = future.select(-1, 0), future.select(-1, 1)
    x = pose0.select(-1, 0).unsqueeze(-1) + c * dx - s * dy
    y = pose0.select(-1, 1).unsqueeze(-1) + s * dx + c * dy
    return torch.stack([x, y], -1)


def relative_distance_loss(pred_future, target_future, pose0, future_mask, vehicle_mask):
    Fs = pred_future.size(2)
    pred_last = to_ego_frame(pred_future.narrow(2, Fs - 1, 1), pose0).squeeze(2)
    true_last = to_ego_frame(target_future.narrow(2, Fs - 1, 1), pose0).squeeze(2)
    d_hat = pred_last - pred_last.narrow(1, 0, 1)
    d = true_last - true_last.narrow(1, 0, 1)
    valid = future_mask.select(2, Fs - 1).logical_and(vehicle_mask)
    valid = valid.logical_and(valid.narrow(1, 0, 1))
    valid = valid.clone()
    valid.select(1, 0).fill_(False)
    return masked_mean((d_hat - d).pow(2).sum(-1), valid)


def compute_loss(out, inp, t):
    terms = {}
    valid = inp["vehicle_mask"]
    terms["start_segment"] = F.cross_entropy(out["segment_logits"][valid], t["start_segment"][valid])
    terms["position"] = -masked_mean(gmm2d_log_prob(out["position"], t["position"]), valid)
    terms["box"] = -masked_mean(gmm2d_log_prob(out["box"], t["box"]), valid)
    terms["heading"] = -masked_mean(gmm1d_log_prob(out["heading"], t["heading"]), valid)
    terms["speed"] = masked_mean((out["speed"] - t["speed"]).pow(2), valid)
    terms["velocity_heading"] = masked_mean(wrap(out["velocity_heading"] - t["velocity_heading"]).abs(), valid)
    future = out["future"]
    step_mask = t["future_mask"].logical_and(valid.unsqueeze(-1))
    terms["trajectory"] = masked_mean((future.narrow(-1, 0, 2) - t["future"].narrow(-1, 0, 2)).pow(2).sum(-1),
                                      step_mask)
    terms["trajectory_heading"] = masked_mean(wrap(future.select(-1, 2) - t["future"].select(-1, 2)).abs(), step_mask)
    terms["trajectory_velocity"] = masked_mean(
        (future.narrow(-1, 3, 2) - t["future"].narrow(-1, 3, 2)).pow(2).sum(-1), step_mask)
    terms["relative_distance"] = relative_distance_loss(future, t["future"], t["pose0"], t["future_mask"], valid)
    total = torch.zeros((), dtype=out["speed"].dtype)
    for name in sorted(terms):  # std::map order
        total = total + WEIGHTS[name] * terms[name]
    return total, terms


# ---- the batch, the step ------------------------------------------------------------------------

def synthetic_batch(B, N, S, Fs):
    """bench_train_step.cc's synthetic_batch(), call for call (torch's global generator)."""
    f32, i64 = torch.float32, torch.int64
    inp, t = {}, {}
    inp["segments"] = torch.rand(B, S, 4, dtype=f32) * 2 - 1
    inp["segment_type"] = torch.randint(0, 8, (B, S), dtype=i64)
    inp["segment_signal"] = torch.randint(0, 4, (B, S), dtype=i64)
    inp["segment_mask"] = torch.ones(B, S, dtype=torch.bool)
    vc = torch.cat([torch.randint(0, 6, (B, N, 1), dtype=i64), torch.randint(0, 4, (B, N, 2), dtype=i64),
                    torch.randint(0, 9, (B, N, 6), dtype=i64), torch.randint(0, 6, (B, N, 1), dtype=i64)], -1)
    vc.select(1, 0).select(-1, 0).fill_(EGO_REGION)
    inp["vehicle_code"] = vc.to(f32)
    inp["interaction_code"] = torch.cat([torch.randint(0, 4, (B, N, 5), dtype=i64),
                                         torch.randint(0, 6, (B, N, 5), dtype=i64)], -1).to(f32)
    inp["vehicle_mask"] = torch.ones(B, N, dtype=torch.bool)
    inp["type"] = vc.select(-1, VEHICLE_CODE_LENGTH - 1).contiguous()
    t["start_segment"] = torch.randint(0, S, (B, N), dtype=i64)
    t["position"] = torch.randn(B, N, 2, dtype=f32)
    t["heading"] = torch.randn(B, N, dtype=f32) * 0.2
    t["speed"] = torch.rand(B, N, dtype=f32) * 15
    t["velocity_heading"] = torch.randn(B, N, dtype=f32) * 0.05
    t["box"] = torch.stack([4 + torch.rand(B, N, dtype=f32), 1.7 + 0.4 * torch.rand(B, N, dtype=f32)], -1)
    t["pose0"] = torch.stack([torch.rand(B, N, dtype=f32) * 80 - 40, torch.rand(B, N, dtype=f32) * 80 - 40,
                              torch.rand(B, N, dtype=f32) * 2 * math.pi - math.pi], -1)
    vel = torch.randn(B, N, 1, 2, dtype=f32) * 5 + torch.randn(B, N, Fs, 2, dtype=f32) * 0.3
    t["future"] = torch.cat([(vel * 0.1).cumsum(2), (torch.randn(B, N, Fs, 1, dtype=f32) * 0.01).cumsum(2), vel], -1)
    t["future_mask"] = torch.ones(B, N, Fs, dtype=torch.bool)
    return inp, t


def make_optimizer(model):
    return torch.optim.AdamW(model.parameters(), lr=3e-4, betas=(0.9, 0.999), eps=1e-8, weight_decay=1e-4)


def train_step(model, opt, inp, t, phases=None):
    t0 = time.perf_counter()
    opt.zero_grad()  # 1.13: set_to_none=False, as the C++ zero_grad()
    out = model(inp)
    t1 = time.perf_counter()
    total, _ = compute_loss(out, inp, t)
    loss = total.item()
    t2 = time.perf_counter()
    total.backward()
    t3 = time.perf_counter()
    norm = torch.nn.utils.clip_grad_norm_(model.parameters(), GRAD_CLIP).item()
    opt.step()
    t4 = time.perf_counter()
    if not (math.isfinite(loss) and math.isfinite(norm)):
        sys.exit("decoder_reference: non-finite loss %g / gradient norm %g" % (loss, norm))
    if phases is not None:
        for k, v in zip(("forward", "loss", "backward", "optimizer"), (t1 - t0, t2 - t1, t3 - t2, t4 - t3)):
            phases[k] += v
    return loss


def parameter_count(model):
    return sum(p.numel() for p in model.parameters() if p.requires_grad)


# ---- --check: the C++ weights and batch ---------------------------------------------------------

def read_dump(directory):
    dtypes = {"f32": np.float32, "i64": np.int64, "u8": np.uint8}
    data = open(os.path.join(directory, "data.bin"), "rb").read()
    out, offset = {}, 0
    for line in open(os.path.join(directory, "manifest.txt")):
        parts = line.split()
        if not parts:
            continue
        name, dt, ndim = parts[0], parts[1], int(parts[2])
        shape = [int(s) for s in parts[3:3 + ndim]]
        count = int(np.prod(shape)) if shape else 1
        a = np.frombuffer(data, dtype=dtypes[dt], count=count, offset=offset).reshape(shape)
        offset += a.nbytes
        tensor = torch.from_numpy(a.copy())
        out[name] = tensor.to(torch.bool) if dt == "u8" else tensor
    return out


def check(directory):
    dump = read_dump(directory)
    model = Decoder(Options())
    params = {k[len("param."):]: v for k, v in dump.items() if k.startswith("param.")}
    mine = dict(model.named_parameters())
    missing = sorted(set(mine) - set(params))
    extra = sorted(set(params) - set(mine))
    if missing or extra:
        sys.exit("decoder_reference: parameter names differ; only here: %s; only in C++: %s" % (missing, extra))
    with torch.no_grad():
        for name, p in mine.items():
            if tuple(p.shape) != tuple(params[name].shape):
                sys.exit("decoder_reference: %s is %s here, %s in C++" % (name, tuple(p.shape),
                                                                          tuple(params[name].shape)))
            p.copy_(params[name])
    print("check: %d parameter tensors loaded by name, every shape equal" % len(mine))
    inp = {k[3:]: v for k, v in dump.items() if k.startswith("in.")}
    t = {k[3:]: v for k, v in dump.items() if k.startswith("tg.")}
    model.eval()
    out = model(inp)
    total, terms = compute_loss(out, inp, t)
    total.backward()
    sq = sum(float(p.grad.double().pow(2).sum()) for p in model.parameters() if p.grad is not None)
    print("RESULT check_loss %.9g" % total.item())
    print("RESULT check_grad_norm %.9g" % math.sqrt(sq))
    for k, v in terms.items():
        print("RESULT check_term_%s %.9g" % (k, v.item()))
    print("RESULT parameters %d" % parameter_count(model))


# ---- --profile: FLOPs of the matrix products by the profiler ------------------------------------

def profile_step(model, opt, inp, t):
    with torch.autograd.profiler.profile(with_flops=True) as prof:
        train_step(model, opt, inp, t)
    flops = sum(e.flops or 0 for e in prof.function_events if e.name in ("aten::mm", "aten::addmm", "aten::bmm"))
    print("profiler: matrix products %.2f GFLOP in one training step" % (flops / 1e9))
    print("RESULT profiler_gflop %.4f" % (flops / 1e9))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--warmup", type=int, default=3)
    ap.add_argument("--batch", type=int, default=16)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--check", metavar="DIR", help="compare with the C++ weights and batch in DIR")
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--serve", action="store_true", help="one timed step per 'step' line on stdin")
    a = ap.parse_args()
    torch.set_num_interop_threads(1)
    torch.set_num_threads(a.threads)
    if a.check:
        check(a.check)
        return
    o = Options()
    torch.manual_seed(a.seed)
    model = Decoder(o)
    model.train()
    opt = make_optimizer(model)
    torch.manual_seed(a.seed + 1)
    inp, t = synthetic_batch(a.batch, o.max_vehicles, 384, o.future_steps)
    for _ in range(a.warmup):
        train_step(model, opt, inp, t)
    phases = {"forward": 0.0, "loss": 0.0, "backward": 0.0, "optimizer": 0.0}
    if a.serve:
        print("READY", flush=True)
        a.steps = 0
        for line in sys.stdin:
            if line.strip() != "step":
                break
            before = sum(phases.values())
            train_step(model, opt, inp, t, phases)
            a.steps += 1
            print("RESULT step_s %.9g" % (sum(phases.values()) - before), flush=True)
        if a.steps == 0:
            return
    else:
        for _ in range(a.steps):
            train_step(model, opt, inp, t, phases)
    total = sum(phases.values())
    sps = a.batch * a.steps / total
    print("PyTorch %s, %d thread(s): %.3f s/step, %.2f samples/s; split: forward %.0f%%, loss %.0f%%, "
          "backward %.0f%%, clip + AdamW %.0f%% (%.0f / %.0f / %.0f / %.0f ms)" % (
              torch.__version__, torch.get_num_threads(), total / a.steps, sps,
              *(100 * phases[k] / total for k in ("forward", "loss", "backward", "optimizer")),
              *(1e3 * phases[k] / a.steps for k in ("forward", "loss", "backward", "optimizer"))))
    if a.profile:
        profile_step(model, opt, inp, t)
    print("RESULT samples_per_s %.6g" % sps)
    print("RESULT parameters %d" % parameter_count(model))
    print("RESULT peak_rss_mib %.1f" % (resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0))


if __name__ == "__main__":
    main()
