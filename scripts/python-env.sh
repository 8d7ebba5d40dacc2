# Which Python the scripts use (README, "The two commands"; docs/decisions.md, issue 26). Sourced, not run,
# by scripts/setup.sh, scripts/test.sh and scripts/paper.sh: it sets and exports PYTHON, and puts that
# interpreter's bin folder first on PATH, so that "$PYTHON", `python3` and `graspopt` are the same one.
# The first of:
#   (a) $PYTHON, when set: used as it is;
#   (b) an active virtual environment: $VIRTUAL_ENV, or a `python3` whose sys.prefix is not sys.base_prefix;
#   (c) the checkout's .venv, when it holds a python;
#   (d) when `python3` is externally managed (PEP 668: an EXTERNALLY-MANAGED file in its stdlib folder, as
#       Debian's /usr/bin/python3 has), a new .venv in the checkout (`python3 -m venv .venv`; on Debian its
#       ensurepip is the package python3-venv, installed here when missing, as setup.sh installs the rest);
#   (e) `python3` as it is, PATH untouched (this machine's pyenv interpreter: nothing created, nothing moved).
# A script that sourced this exports GRASPOPT_PYTHON_ENV, so the scripts it runs (setup.sh from paper.sh
# and test.sh) keep its decision without deciding again.
#   GRASPOPT_CHECKOUT      the checkout whose .venv is used or made (default: the folder above this script)
#   GRASPOPT_VENV_OPTIONS  more options for `python3 -m venv` (tests/test_setup_env.py: --without-pip, fast;
#                          the set-up itself needs the venv's pip)

# install_debian_packages PACKAGE...: apt-get install those not installed yet (with sudo when not root).
install_debian_packages() {
  local missing=() p SUDO=""
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "setup: installing Debian packages: ${missing[*]}"
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq &&
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}" >/dev/null
}

_graspopt_python_env() {
  local checkout venv shown facts in_venv managed exe options created=0
  checkout=${GRASPOPT_CHECKOUT:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)}
  venv=$checkout/.venv
  shown=$venv; [ "$checkout" = "$PWD" ] && shown=.venv
  # (a), or the decision of the script that ran this one
  if [ -n "${PYTHON:-}" ]; then
    [ -n "${GRASPOPT_PYTHON_ENV:-}" ] && return 0
    exe=$(command -v "$PYTHON") || { echo "setup: PYTHON=$PYTHON is not a command" >&2; return 1; }
    _graspopt_path_first "$(cd "$(dirname "$exe")" && pwd)"
    return 0
  fi
  # (b), an activated one
  if [ -n "${VIRTUAL_ENV:-}" ]; then
    if [ -x "$VIRTUAL_ENV/bin/python" ]; then
      PYTHON=$VIRTUAL_ENV/bin/python
      _graspopt_path_first "$VIRTUAL_ENV/bin"
      return 0
    fi
    echo "setup: VIRTUAL_ENV=$VIRTUAL_ENV holds no bin/python; ignoring it" >&2
  fi
  # (c)
  if [ -x "$venv/bin/python" ]; then
    echo "setup: using the virtual environment $shown; afterwards: . $shown/bin/activate" >&2
    PYTHON=$venv/bin/python
    _graspopt_path_first "$venv/bin"
    return 0
  fi
  if ! command -v python3 >/dev/null 2>&1; then  # a bare Debian (its container images have no Python)
    install_debian_packages python3 python3-venv || return 1
  fi
  facts=$(python3 -c '
import os, sys, sysconfig
in_venv = sys.prefix != sys.base_prefix
managed = not in_venv and os.path.isfile(os.path.join(sysconfig.get_path("stdlib"), "EXTERNALLY-MANAGED"))
print(int(in_venv), int(managed), sys.executable)') || { echo "setup: python3 does not run" >&2; return 1; }
  read -r in_venv managed exe <<<"$facts"
  # (b), a venv's python3 first on PATH without its activation
  if [ "$in_venv" = 1 ]; then
    PYTHON=$exe
    _graspopt_path_first "$(dirname "$exe")"
    return 0
  fi
  # (e)
  if [ "$managed" = 0 ]; then
    PYTHON=python3
    return 0
  fi
  # (d)
  read -r -a options <<<"${GRASPOPT_VENV_OPTIONS:-}"
  case " ${options[*]} " in
    *" --without-pip "*) ;;
    *) python3 -c 'import ensurepip' 2>/dev/null || install_debian_packages python3-venv || return 1 ;;
  esac
  [ -e "$venv" ] || created=1
  if ! python3 -m venv "${options[@]}" "$venv" >&2; then
    [ "$created" -eq 1 ] && rm -rf -- "$venv"
    echo "setup: python3 -m venv $shown failed (python3 is externally managed, PEP 668, so pip needs a virtual environment)" >&2
    return 1
  fi
  echo "setup: using the virtual environment $shown, created now (Debian's Python is externally managed, PEP 668); afterwards: . $shown/bin/activate" >&2
  PYTHON=$venv/bin/python
  _graspopt_path_first "$venv/bin"
}

_graspopt_path_first() {  # _graspopt_path_first DIR: DIR first on PATH (unless it is already)
  case "$PATH" in
    "$1" | "$1":*) ;;
    *) PATH=$1:$PATH ;;
  esac
}

_graspopt_python_env || exit 1
export PYTHON PATH
export GRASPOPT_PYTHON_ENV=1
