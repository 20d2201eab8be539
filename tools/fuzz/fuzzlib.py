"""Shared by the fuzz scripts: seeded random mutations of JSON/YAML documents.

Mutated files go to WORK; WORK/../robots links to the repo's robots/ so that the examples'
relative URDF paths ("../robots/...") still resolve."""
import os, random, copy
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WORK = '/tmp/gtamp-fuzz/x'
os.makedirs(WORK, exist_ok=True)
if not os.path.exists('/tmp/gtamp-fuzz/robots'):
    os.symlink(ROOT + '/robots', '/tmp/gtamp-fuzz/robots')
weird = [None, -1, 0, 1e308, -1e308, "x", "", [], {}, True, 3.5, 2**40, [1, 2], {"a": 1}, "NaN"]
def paths(o, p=()):
    yield p
    if isinstance(o, dict):
        for k, v in o.items(): yield from paths(v, p + (k,))
    elif isinstance(o, list):
        for i, v in enumerate(o): yield from paths(v, p + (i,))
def get(o, p):
    for k in p: o = o[k]
    return o
def mutate(doc):
    ps = [p for p in paths(doc) if p]
    p = random.choice(ps)
    parent = get(doc, p[:-1]); k = p[-1]
    r = random.random()
    if r < 0.25 and isinstance(parent, dict): del parent[k]; return 'del ' + str(p)
    if r < 0.35 and isinstance(parent, list): del parent[k]; return 'del ' + str(p)
    if r < 0.5 and isinstance(parent[k], (int, float)) and not isinstance(parent[k], bool):
        parent[k] = random.choice([-parent[k], parent[k] * 1000, 0, -1e-9, 1e9]); return 'num ' + str(p)
    if r < 0.6 and isinstance(parent[k], list) and parent[k]:
        parent[k].append(copy.deepcopy(parent[k][0])); return 'dup ' + str(p)
    if r < 0.7 and isinstance(parent[k], str):
        parent[k] = random.choice(['nosuch', '', parent[k] + '_x', '../../etc/passwd']); return 'str ' + str(p)
    parent[k] = random.choice(weird); return 'set ' + str(p) + ' = ' + repr(parent[k])
