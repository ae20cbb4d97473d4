#!/bin/bash
# pip installs the module into a fresh venv (--system-site-packages: Debian's numpy), offline
# (--no-build-isolation: Debian's setuptools and wheel), reusing this build tree
# (GRFT_CMAKE_BUILD_DIR, so the test builds nothing); then docs/python.md's `# run:` blocks run
# with the venv's interpreter from outside the source tree, finding the shipped tables by name.
#   test_pip_install.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 build=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
/usr/bin/python3 -m venv --system-site-packages "$work/venv"
# pip builds in a copy of the tree, so the source tree gets no build/ or egg-info of pip's.
mkdir -p "$work/src"
tar -C "$src" --exclude=./build --exclude=./out --exclude=./.git -cf - . | tar -C "$work/src" -xf -
GRFT_CMAKE_BUILD_DIR="$build" "$work/venv/bin/pip" install --no-build-isolation --no-deps --no-index -q "$work/src"
ls "$work"/venv/lib/python3*/site-packages/grft.pyi > /dev/null || { echo "pip did not install the type stubs grft.pyi" >&2; exit 1; }
found=$(cd / && "$work/venv/bin/python" -c "import grft; print(grft.data_path('tables/dem_glass_ding2011.csv'))")
case "$found" in
  "$work/venv/share/grft/"*) echo "data found in the venv: $found" ;;
  *) echo "grft.data_path found $found, not the venv's share/grft" >&2; exit 1 ;;
esac
"$work/venv/bin/python" - "$src/docs/python.md" "$work" <<'PY'
import re, subprocess, sys
text = open(sys.argv[1]).read()
blocks = [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if b.startswith("# run:")]
assert blocks, "docs/python.md has no '# run:' block"
for i, b in enumerate(blocks):
    path = "%s/doc_block_%d.py" % (sys.argv[2], i)
    open(path, "w").write(b)
    r = subprocess.run([sys.executable, path], cwd="/", capture_output=True, text=True)
    print(r.stdout, end="")
    if r.returncode:
        sys.exit("docs/python.md block %d failed:\n%s" % (i, r.stderr))
print("%d block(s) of docs/python.md ran" % len(blocks))
PY
