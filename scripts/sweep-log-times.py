#!/usr/bin/env python3
"""Slot times per sweep from a `gaitopt sweep` (or all.sh) log: the wall seconds of the
chain jobs it solved (copies left out) and of the certification re-solves, the re-solves
lower than the job by more than the margin (1e-4), and the re-solves per round.

    scripts/sweep-log-times.py LOG
"""
import re, sys, collections
chain=collections.defaultdict(float); nchain=collections.Counter()
cert=collections.defaultdict(float); ncert=collections.Counter(); kept=collections.Counter()
rounds=collections.defaultdict(list)
for line in open(sys.argv[1]):
    m=re.match(r'\[\d+/\d+\] ([^/]+)/\S+: \S+ \(([\d.]+) s(, copied)?',line)
    if m:
        if not m.group(3): chain[m.group(1)]+=float(m.group(2)); nchain[m.group(1)]+=1
        continue
    m=re.match(r'  ([^/]+)/\S+ from (\S+) \((neighbour|beaten by)\): (\S+), objective ([\d.]+) \(was ([\d.]+)\) \(([\d.]+) s\)',line)
    if m:
        s=m.group(1); cert[s]+=float(m.group(7)); ncert[s]+=1
        new,old=float(m.group(5)),float(m.group(6))
        if new<old*(1-1e-4): kept[s]+=1
        continue
    m=re.match(r'(\S+): certify round (\d+): (\d+) re-solves',line)
    if m: rounds[m.group(1)].append(int(m.group(3)))
for s in sorted(set(chain)|set(cert)):
    print(f"{s}: chains {nchain[s]} solved, {chain[s]:.0f} slot s; certify {ncert[s]} re-solves ({kept[s]} lower beyond margin), {cert[s]:.0f} slot s, rounds {rounds.get(s)}")
print("total slot s", sum(chain.values())+sum(cert.values()))
