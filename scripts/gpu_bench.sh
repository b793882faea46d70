#!/usr/bin/env bash
# The viewer's frame on a real GPU: `freeform bench --gpu` (freeform/viewer/bench/headless.py):
# 1,001 rosettes interlaced with faces drawn headless at 1280x720, 1920x1080 and 3840x2160, each
# single-sampled (the viewer's default) and with 4x multisampling, through EGL, which glvnd routes
# to the GPU's driver (NVIDIA's libEGL_nvidia where it is installed; no display needed), plus the
# live window's rows where a display runs (on that GPU only if its X server does).
#
#   scripts/gpu_bench.sh [OUT.json]      (default gpu_bench.json; run in the project's venv)
set -euo pipefail
out="${1:-gpu_bench.json}"
vendor=/usr/share/glvnd/egl_vendor.d/10_nvidia.json
if [[ -z "${__EGL_VENDOR_LIBRARY_FILENAMES:-}" && -f "$vendor" ]]; then
  export __EGL_VENDOR_LIBRARY_FILENAMES="$vendor"  # NVIDIA's EGL, not Mesa's
fi
renderer=$(python -c 'from freeform.render.gl.context import headless_context as c
print(c().info["GL_RENDERER"])')
echo "GL renderer: $renderer"
case "$renderer" in
  *llvmpipe*|*softpipe*) echo "warning: a software renderer, not a GPU (is the GPU's EGL installed?)" >&2 ;;
esac
python -m freeform bench --gpu --json "$out"
