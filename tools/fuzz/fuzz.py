# Mutates the example problems (seeded) and runs gtamp plan/check/predicates/cmtg on them;
# prints BAD for a crash, a hang or an internal error (exit 3). Usage: fuzz.py SEED COUNT
import json, random, subprocess, sys, os, copy, tempfile
from fuzzlib import ROOT, WORK, mutate
random.seed(int(sys.argv[1]) if len(sys.argv) > 1 else 1)
N = int(sys.argv[2]) if len(sys.argv) > 2 else 60
G = ROOT + '/build/tools/gtamp'
srcs = ['tiny.json', 'packaging.json', 'box_moving.json', 'roof_bolting_1.json']
bad = []
for i in range(N):
    src = random.choice(srcs)
    doc = json.load(open(ROOT + '/examples/' + src))
    what = [mutate(doc) for _ in range(random.choice([1, 1, 2, 3]))]
    fd, path = tempfile.mkstemp(suffix='.json', dir=WORK); os.close(fd)
    # URDF paths are relative to the example dir: write the file there-ish via absolute paths
    txt = json.dumps(doc)
    open(path, 'w').write(txt)
    cmd = [G, random.choice(['plan', 'plan', 'check', 'predicates', 'cmtg']), path] + ([] )
    if cmd[1] == 'plan': cmd += ['--in-process', '--budget', '5', '--first']
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60, cwd=ROOT + '/examples')
        rc = r.returncode; err = (r.stderr or '')[-300:]
    except subprocess.TimeoutExpired:
        rc = 'timeout'; err = ''
    tag = 'ok' if rc in (0, 1, 2) else 'BAD'
    if tag == 'BAD' or (rc == 2 and not err.strip()):
        bad.append((src, what, cmd[1], rc, err, path))
        print('BAD', src, what, cmd[1], rc, err.strip().replace('\n', ' | ')[:300], path, flush=True)
    else:
        os.unlink(path)
print('done', N, 'bad', len(bad))
