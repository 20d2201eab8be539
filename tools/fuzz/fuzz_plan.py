# Mutates examples/tiny_plan.json (seeded) and validates it; BAD for anything but exit 0/1/2.
import json, random, subprocess, sys, os, copy, tempfile
from fuzzlib import ROOT, WORK, mutate
random.seed(int(sys.argv[1])); N = int(sys.argv[2])
G = ROOT + '/build/tools/gtamp'
bad = 0
for i in range(N):
    doc = json.load(open(ROOT + '/examples/tiny_plan.json'))
    what = [mutate(doc) for _ in range(random.choice([1, 2]))]
    path = WORK + '/plan_%d.json' % i
    json.dump(doc, open(path, 'w'))
    try:
        r = subprocess.run([G, 'validate', ROOT + '/examples/tiny.json', path], capture_output=True, text=True, timeout=60)
        rc = r.returncode; err = r.stderr[-300:] + r.stdout[-200:]
    except subprocess.TimeoutExpired:
        rc = 'timeout'; err = ''
    if rc not in (0, 1, 2):
        bad += 1; print('BAD', what, rc, err.replace('\n', ' | '), path, flush=True)
print('done', N, 'bad', bad)
