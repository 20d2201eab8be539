# Mutates navigation maps (seeded) and plans them; BAD for a crash, a hang or exit 3.
import yaml, random, subprocess, sys, glob
from fuzzlib import ROOT, WORK, mutate
random.seed(int(sys.argv[1])); N = int(sys.argv[2])
G = ROOT + '/build/tools/gtamp'
maps = sorted(glob.glob(ROOT + '/examples/navigation/scenario*.yaml')) + sorted(glob.glob(ROOT + '/examples/navigation/authors/*.yaml'))[:4]
bad = 0
for i in range(N):
    src = random.choice(maps)
    doc = yaml.safe_load(open(src))
    what = [mutate(doc) for _ in range(random.choice([1, 2]))]
    path = WORK + '/map_%d.yaml' % i
    yaml.safe_dump(doc, open(path, 'w'))
    try:
        r = subprocess.run([G, 'nav', 'plan', path, '-o', WORK + '/navplan.json'], capture_output=True, text=True, timeout=120)
        rc = r.returncode; err = r.stderr[-300:]
    except subprocess.TimeoutExpired:
        rc = 'timeout'; err = ''
    if rc not in (0, 1, 2):
        bad += 1; print('BAD', src.split('/')[-1], what, rc, err.replace('\n', ' | '), path, flush=True)
print('done', N, 'bad', bad)
