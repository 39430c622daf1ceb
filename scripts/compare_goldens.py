"""Old and new goldens equal except for profile.columns (which only table uploads gain).

Usage: python3 scripts/compare_goldens.py OLD_DIR tests/golden (no packages needed).
"""
import json, pathlib, sys
old, new = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
names = sorted(p.name for p in new.iterdir())
assert names == sorted(p.name for p in old.iterdir()), "golden files added or removed"
def strip(v):
    if isinstance(v, dict) and isinstance(v.get("profile"), dict):
        v = dict(v); v["profile"] = {k: x for k, x in v["profile"].items() if k != "columns"}
    return v
changed = 0
for n in names:
    a, b = (old / n).read_bytes(), (new / n).read_bytes()
    if a == b:
        continue
    # An HTTP golden starts with a status line ("200 application/json"); the CLI's is JSON alone.
    def split(t):
        head, _, body = t.partition(b"\n")
        return (head, body) if not t.lstrip().startswith(b"{") else (b"", t)
    (ha, a), (hb, b) = split(a), split(b)
    assert ha == hb, f"{n}: status line differs"
    try:
        ja, jb = json.loads(a), json.loads(b)
    except ValueError:
        sys.exit(f"{n}: not JSON and differs")
    assert strip(ja) == strip(jb), f"{n}: differs beyond profile.columns"
    assert "columns" not in ja.get("profile", {}) and "columns" in jb["profile"], n
    changed += 1
    print(n, "gains profile.columns =", jb["profile"]["columns"])
print(f"{changed} changed, {len(names) - changed} identical")
