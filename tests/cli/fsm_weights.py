#!/usr/bin/env python3
"""A model file's (.fsm) weights, read by the layout of core/flow/model_file.h, apart from
its training metadata (wall-clock seconds differ between otherwise identical runs).

  fsm_weights.py FILE          SHA-256 of the tensors' names, shapes and float32 values
  fsm_weights.py A B           the largest relative difference between A's and B's
                               tensors, |a - b|_inf / max(|a|_inf, 1e-12) per tensor
"""
import array
import hashlib
import struct
import sys


def tensors(path):
    b = open(path, 'rb').read()
    pos = 0

    def take(n):
        nonlocal pos
        out = b[pos:pos + n]
        if len(out) != n:
            sys.exit('fsm_weights: %s: truncated' % path)
        pos += n
        return out

    def u32():
        return struct.unpack('<I', take(4))[0]

    if take(8) != b'FSMODEL\0':
        sys.exit('fsm_weights: %s: not a model file' % path)
    version = u32()
    take(u32())                    # configuration JSON
    for _ in range(4):
        take(4 * u32())            # feature statistics
    joints = u32()
    for _ in range(joints):        # skeleton joints: name, parent
        take(u32())
        take(4)
    if version >= 2:               # body: rig name, a rest offset (3 f64) per joint
        take(u32())
        take(3 * 8 * joints)
    take(6 * 8)                    # meta: steps, epochs, nll, frames, seed, seconds
    take(u32())                    # note
    if version >= 3:               # posture prior: f32vec, i64 clips
        take(4 * u32())
        take(8)
    if version >= 4:               # style metric: f32vec projection; with one, 2 i32, 2 i64, 4 f64, 2 f32vec
        if u32():
            pos -= 4
            take(4 * u32())
            take(2 * 4 + 2 * 8 + 4 * 8)
            take(4 * u32())
            take(4 * u32())
            if version >= 5:       # its style groups: 2 f32vec (means, posture priors)
                take(4 * u32())
                take(4 * u32())
    out = []
    for _ in range(u32()):
        name = take(u32())
        trainable = take(1)
        dims = take(8 * u32())
        count = struct.unpack('<Q', take(8))[0]
        out.append((name, trainable + dims, take(4 * count)))
    if len(b) - pos != 8:          # only the checksum may follow
        sys.exit('fsm_weights: %s: %d bytes after the tensors' % (path, len(b) - pos - 8))
    if not out:
        sys.exit('fsm_weights: %s: no tensors' % path)
    return out


if len(sys.argv) == 2:
    h = hashlib.sha256()
    for name, shape, values in tensors(sys.argv[1]):
        h.update(name + shape + values)
    print(h.hexdigest())
elif len(sys.argv) == 3:
    a, b = tensors(sys.argv[1]), tensors(sys.argv[2])
    if [(n, s) for n, s, _ in a] != [(n, s) for n, s, _ in b]:
        sys.exit('fsm_weights: the two files hold different tensors')
    worst = 0.0
    for (_, _, va), (_, _, vb) in zip(a, b):
        x, y = array.array('f', va), array.array('f', vb)
        diff = max((abs(p - q) for p, q in zip(x, y)), default=0.0)
        scale = max(max((abs(p) for p in x), default=0.0), 1e-12)
        worst = max(worst, diff / scale)
    print('%.3e' % worst)
else:
    sys.exit(__doc__)
