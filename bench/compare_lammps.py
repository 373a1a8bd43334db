#!/usr/bin/env python3
"""Summarises bench/compare_lammps.sh: speed ratio at each code's best skin, and
the steady plate velocity of both codes on the same packings."""
import collections
import statistics
import sys


def speed(path):
    rates = collections.defaultdict(list)
    header = []
    for line in open(path):
        if line.startswith('#'):
            header.append(line.strip())
            continue
        code, phi, skin, _rep, rate = line.split()
        rates[(code, phi, skin)].append(float(rate))
    print('\n'.join(header))
    print('\n## Speed: particle-steps per second (all particles, one thread), median over runs\n')
    print('| phi | skin | LAMMPS | jamfarm | ratio |')
    print('| --- | --- | --- | --- | --- |')
    phis = sorted({k[1] for k in rates})
    skins = sorted({k[2] for k in rates}, key=float)
    for phi in phis:
        best = {}
        for skin in skins:
            med = {c: statistics.median(rates[(c, phi, skin)]) for c in ('lammps', 'jamfarm')}
            for c, v in med.items():
                if v > best.get(c, (0, None))[0]:
                    best[c] = (v, skin)
            print(f"| {phi} | {skin} | {med['lammps']:.3g} | {med['jamfarm']:.3g} | {med['jamfarm'] / med['lammps']:.2f} |")
        lb, jb = best['lammps'], best['jamfarm']
        print(f"| {phi} | best | {lb[0]:.3g} (skin {lb[1]}) | {jb[0]:.3g} (skin {jb[1]}) | **{jb[0] / lb[0]:.2f}** |")


def physics(path):
    series = collections.defaultdict(list)
    for line in open(path):
        code, seed, t, v = line.split()
        series[(code, seed)].append((float(t), float(v)))
    print('\n## Physics: plate velocity (D/tau) on the same packings\n')
    print('Mean over the second half of each run (t > T/2).\n')
    print('| seed | LAMMPS | jamfarm |')
    print('| --- | --- | --- |')
    means = collections.defaultdict(list)
    for seed in sorted({k[1] for k in series}, key=int):
        row = []
        for code in ('lammps', 'jamfarm'):
            s = series[(code, seed)]
            t_end = max(t for t, _ in s)
            m = statistics.mean(v for t, v in s if t > t_end / 2)
            means[code].append(m)
            row.append(f'{m:.2f}')
        print(f'| {seed} | {row[0]} | {row[1]} |')
    lm, jm = means['lammps'], means['jamfarm']
    spread = max(statistics.stdev(lm), statistics.stdev(jm)) if len(lm) > 1 else float('nan')
    diff = statistics.mean(jm) - statistics.mean(lm)
    print(f'| mean | {statistics.mean(lm):.2f} +- {statistics.stdev(lm):.2f} | '
          f'{statistics.mean(jm):.2f} +- {statistics.stdev(jm):.2f} |')
    verdict = 'within' if abs(diff) <= spread else 'OUTSIDE'
    print(f'\nDifference of the means {diff:+.2f} D/tau; spread between seeds {spread:.2f}: {verdict} the spread.')


if __name__ == '__main__':
    speed(sys.argv[1])
    physics(sys.argv[2])
