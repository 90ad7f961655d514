#!/usr/bin/python3
"""PyTorch reference for the `lstm` coupling conditioner (core/flow/lstm_conditioner.h).

torch.nn.LSTM over the 10 context frames [x; c] (66 each), its last hidden state with the
query [a'_t; c_t] (34) into mlp (Linear + ReLU) and head (Linear -> 64). Everything in
float64 with random (non-zero) heads; the loss is sum(R * mus) for a random R, so the
gradients are those of a random upstream dL/dmus.

Writes DIR/<name>.npy (float64) for the inputs ctx (n, 10, 66), a (n, 31), ct (n, 3),
R (n, 64), the output mus (n, 64), dL/da (n, 31), every parameter under the C++ names
(lstm.weight_ih, lstm.weight_hh, lstm.bias = b_ih + b_hh, mlp.{weight,bias} for the
ReLU layer, head.{weight,bias}) and its
gradient (grad.<name>), plus DIR/meta.json ({"rows", "hidden", "head"}).

    /usr/bin/python3 bench/lstm_reference/lstm_reference.py --out DIR [--seed S]
    [--rows N] [--hidden H] [--head F]

Used by tests/flow/lstm_conditioner_test.cpp when torch is installed (Debian python3-torch).
"""
import argparse
import json
import os

import numpy as np
import torch

p = argparse.ArgumentParser()
p.add_argument("--out", required=True)
p.add_argument("--seed", type=int, default=0)
p.add_argument("--rows", type=int, default=5)
p.add_argument("--hidden", type=int, default=6)
p.add_argument("--head", type=int, default=7)
a = p.parse_args()
torch.manual_seed(a.seed)
torch.set_default_dtype(torch.float64)
n, H, F = a.rows, a.hidden, a.head
D, DC, DA, TAU = 63, 3, 31, 10

lstm = torch.nn.LSTM(D + DC, H, num_layers=1, batch_first=True)
head0 = torch.nn.Linear(H + DA + DC, F)
head1 = torch.nn.Linear(F, 2 * (D - DA))   # random here; the model zero-initialises it

ctx = torch.randn(n, TAU, D + DC)
aq = torch.randn(n, DA, requires_grad=True)
ct = torch.randn(n, DC)
R = torch.randn(n, 2 * (D - DA))

_, (h_last, _) = lstm(ctx)                   # h_last: (1, n, H), the state after frame t-1
q = torch.cat([h_last[0], aq, ct], dim=1)
mus = head1(torch.relu(head0(q)))
(R * mus).sum().backward()

os.makedirs(a.out, exist_ok=True)
def save(name, t):
    np.save(os.path.join(a.out, name + ".npy"), t.detach().numpy().astype(np.float64))
for name, t in [("ctx", ctx), ("a", aq), ("ct", ct), ("R", R), ("mus", mus), ("grad.a", aq.grad)]:
    save(name, t)
params = {
    "lstm.weight_ih": (lstm.weight_ih_l0, lstm.weight_ih_l0.grad),
    "lstm.weight_hh": (lstm.weight_hh_l0, lstm.weight_hh_l0.grad),
    # one bias in C++: b_ih + b_hh (their gradients are equal)
    "lstm.bias": (lstm.bias_ih_l0 + lstm.bias_hh_l0, lstm.bias_ih_l0.grad),
    "mlp.weight": (head0.weight, head0.weight.grad),
    "mlp.bias": (head0.bias, head0.bias.grad),
    "head.weight": (head1.weight, head1.weight.grad),
    "head.bias": (head1.bias, head1.bias.grad),
}
for name, (v, g) in params.items():
    save(name, v)
    save("grad." + name, g)
json.dump({"rows": n, "hidden": H, "head": F, "params": list(params)}, open(os.path.join(a.out, "meta.json"), "w"))
