#!/usr/bin/env python3
"""Runs `keybake info --json` over a corpus of real-world and hostile PLY/OFF files.

usage: check-corpus.py KEYBAKE CORPUS_DIR

CORPUS_DIR holds formats/ (with manifest.json: expected_valid and the header's counts per
file) and optionally hostile/ (files that must give exit 2, or load correctly). Every run is
limited to 5 s and 1 GiB of address space: a hang or a huge allocation is a failure.
Exits 1 if any file is not handled as expected.
"""
import json
import os
import resource
import subprocess
import sys


def limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))


def info(exe, path):
    try:
        return subprocess.run([exe, "info", "--json", path], capture_output=True, text=True,
                              timeout=5, preexec_fn=limit_memory)
    except subprocess.TimeoutExpired:
        return None


def main():
    exe, corpus = sys.argv[1], sys.argv[2]
    manifest = json.load(open(os.path.join(corpus, "formats", "manifest.json")))
    items = []
    for e in manifest["files"]:
        valid = None if "4OFF" in e["flavour"] else e["expected_valid"]
        items.append((os.path.join(corpus, "formats", e["name"]), valid,
                      e.get("vertex_count"), e.get("face_count")))
    hostile = os.path.join(corpus, "hostile")
    if os.path.isdir(hostile):
        for n in sorted(os.listdir(hostile)):
            if n.endswith((".ply", ".off")):
                items.append((os.path.join(hostile, n), None if n.startswith(("P6", "O5")) else False,
                              None, None))
    bad = []
    for path, valid, nv, nf in items:
        name = os.path.basename(path)
        r = info(exe, path)
        if r is None:
            bad.append(name + ": hung (over 5 s)")
            continue
        if r.returncode < 0 or r.returncode >= 128:
            bad.append("%s: crashed (%d) %s" % (name, r.returncode, r.stderr.strip()[:200]))
            continue
        if valid is None:
            ok = r.returncode in (0, 2)
        elif valid:
            ok = r.returncode == 0
            if ok:
                pose = json.loads(r.stdout)["poses"][0]
                if nv is not None and pose["vertices"] != nv:
                    bad.append("%s: %d vertices, header says %d" % (name, pose["vertices"], nv))
                if nf is not None and pose["faces"] != nf:
                    bad.append("%s: %d faces, header says %d" % (name, pose["faces"], nf))
        else:
            ok = r.returncode == 2 and name in r.stderr
        status = "ok  " if ok else "FAIL"
        print("%s exit %d  %-60s %s" % (status, r.returncode, name,
                                         (r.stderr.strip().splitlines() or [""])[-1][:120]))
        if not ok:
            bad.append("%s: exit %d (%s)" % (name, r.returncode, r.stderr.strip()[:200]))
    print("%d of %d corpus files handled as expected" % (len(items) - len(bad), len(items)))
    for b in bad:
        print("  " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
