#!/usr/bin/env bash
# Runs every test of proppack on a fresh machine, installing what the tests
# need by itself: a Python venv (.venv) with the package and its extras (plot,
# study, viz, dem: matplotlib, pandas/dask/pyarrow/scipy, pyvista, and LAMMPS
# with MPICH from PyPI for the compaction tests), pytest, the VTK reader, and
# nbclient with ipykernel (to run the tutorial notebook, docs/tutorial.ipynb);
# LIGGGHTS from Debian when it is missing and apt-get can run (the DEM
# round-trip test of the LAMMPS data files); and Mesa's EGL for rendering off
# screen (the pyvista test). Each install says what it installs.
#
#   ./scripts/test.sh            # everything (what CI runs)
#
# Steps: format, lints and docs of every crate; Rust unit, integration, doc
# and CLI tests; the 1e6-sphere check in release mode; the Python suite
# against the wheel, the sdist and the oldest supported numpy (venvs in
# target/python, the wheel's in .venv); the smoke mode of the cross-tool
# benchmark; the docs site (Sphinx in .venv, warnings as errors) in
# target/docs-site, with the Rust API docs in its rust/.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n==> %s\n' "$*"; }

step "LIGGGHTS (for the DEM round-trip test)"
if ! command -v liggghts >/dev/null 2>&1; then
    if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
        echo "installing Debian's liggghts (with the MPI and VTK libraries it links; about 500 packages, once per machine)"
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts >/dev/null
    else
        echo "liggghts is not installed and apt-get cannot run here: its test will be skipped"
    fi
fi

step "EGL (for the off-screen pyvista test)"
# VTK's pip wheels render off screen through EGL when Mesa's EGL and its
# software (llvmpipe) driver are there; no X server is needed.
if ! ldconfig -p 2>/dev/null | grep -q 'libEGL_mesa.so'; then
    if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
        echo "installing Mesa's EGL and software renderer from Debian (libegl1 libegl-mesa0 libgl1-mesa-dri)"
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libegl1 libegl-mesa0 libgl1-mesa-dri >/dev/null
    else
        echo "Mesa's EGL is not installed and apt-get cannot run here: the off-screen pyvista test may fail"
    fi
fi

step "format, lints, docs"
cargo fmt --all -- --check
# --all-features: the optional nalgebra conversions are linted, documented and
# tested too; the release step below builds the default (feature-off) core.
cargo clippy --workspace --all-targets --all-features --locked -- -D warnings
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --all-features --locked

step "Rust tests (unit, integration, doc, CLI)"
cargo test --workspace --all-features --locked

step "1e6 spheres through the checker, and the slow flow cases (release)"
cargo test --release --locked -p proppack-core --test suite -- --ignored
cargo test --release --locked -p proppack-flow --test suite -- --ignored

# The Python package is tested as users get it: the abi3 wheel, installed
# into a fresh venv and imported from outside the source tree (so that
# `python/proppack` cannot shadow it); the sdist, built and installed once;
# and the wheel with the oldest numpy that pyproject.toml allows.
root=$PWD
py=target/python
outside=$(mktemp -d)
trap 'rm -rf "$outside"' EXIT
# The whole Python suite with the venv $1, from outside the repository.
python_suite() {
    (cd "$outside" \
        && "$root/$1/bin/python" -c 'import proppack, sys; print("proppack from", proppack.__file__); sys.exit("site-packages" not in proppack.__file__)' \
        && "$root/$1/bin/python" -m pytest "$root/tests/python" -q -p no:cacheprovider --rootdir "$root")
}

step "Python: build the wheel and the sdist"
rm -rf "$py" && mkdir -p "$py"
python3 -m venv "$py/build"
"$py/build/bin/python" -m pip install -q --upgrade pip "maturin>=1.5,<2"
"$py/build/bin/maturin" build --release --locked -q -o "$py/dist"
"$py/build/bin/maturin" sdist -o "$py/dist" >/dev/null
wheel=$(ls "$py"/dist/proppack-*.whl)
sdist=$(ls "$py"/dist/proppack-*.tar.gz)
echo "wheel $(basename "$wheel"): $(wc -c <"$wheel") bytes; sdist $(wc -c <"$sdist") bytes"

step "Python tests against the wheel"
rm -rf .venv
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q "$wheel[plot,study,viz,dem]" pytest vtk nbclient ipykernel
python_suite .venv

step "docs site (Sphinx, warnings as errors)"
echo "installing the docs toolchain into .venv (docs/requirements.txt: sphinx, pydata-sphinx-theme, numpydoc, sphinx-gallery, myst-parser, myst-nb)"
.venv/bin/python -m pip install -q -r docs/requirements.txt
# The gallery and the tutorial run against the wheel; nothing of an earlier build is reused.
rm -rf target/docs-site docs/auto_examples
.venv/bin/sphinx-build -W --keep-going -q -b html docs target/docs-site
# The Rust API docs of the first step, which the site's index links under rust/.
cp -r target/doc target/docs-site/rust
for link in $(grep -o 'href="rust/[^"]*"' target/docs-site/index.html | sed 's/^href="//; s/"$//'); do
    [ -f "target/docs-site/$link" ] || { echo "target/docs-site/index.html links $link, which rustdoc did not write"; exit 1; }
done
echo "the site is in target/docs-site"

step "Python tests against the sdist"
# Built in a fresh venv by pip, sharing target/ for the dependencies: a file
# missing from the sdist still fails the build (its crates build from the
# unpacked sources).
python3 -m venv "$py/sdist"
CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}" "$py/sdist/bin/python" -m pip install -q "$sdist" pytest
python_suite "$py/sdist"

step "Python tests with the oldest numpy"
floor=$(sed -n 's/.*"numpy>=\([0-9.]*\)".*/\1/p' pyproject.toml)
python3 -m venv "$py/oldest"
if "$py/oldest/bin/python" -m pip install -q --only-binary=numpy "numpy==$floor" 2>/dev/null; then
    "$py/oldest/bin/python" -m pip install -q "$wheel" pytest
    python_suite "$py/oldest"
else
    echo "numpy $floor (the floor in pyproject.toml) has no wheel for this Python: skipped"
fi

if [ -f benches/compare.py ]; then
    step "cross-tool benchmark, smoke mode"
    .venv/bin/python benches/compare.py --smoke
fi

printf '\nall tests passed\n'
