"""Installs the staged package (BUILD/python) for the interpreter running
this script, as a wheel install would lay it out (the package folder and a
.dist-info with METADATA, INSTALLER, RECORD, so pip lists and uninstalls
it), without a build backend: a pyenv or venv python3 often has pip but
not `wheel`, and there is no network to fetch it.

Usage: python3 install.py STAGED [--user]
Writes into the interpreter's purelib (its user site with --user, or when
purelib is not writable); an earlier matfit there is replaced.  Exit 1
with the reason on a failure."""
import base64
import hashlib
import os
import shutil
import site
import sys
import sysconfig
import tempfile


def record_line(root, path):
    with open(path, "rb") as f:
        data = f.read()
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return "%s,sha256=%s,%d" % (os.path.relpath(path, root), digest, len(data))


def main(argv):
    if len(argv) < 2 or not os.path.isdir(os.path.join(argv[1], "matfit")):
        sys.stderr.write("install.py: usage: install.py STAGED [--user] (STAGED holds matfit/)\n")
        return 2
    staged = argv[1]
    version = open(os.path.join(staged, "VERSION")).read().strip()
    dest = sysconfig.get_paths()["purelib"]
    if "--user" in argv or not os.access(dest if os.path.isdir(dest) else os.path.dirname(dest),
                                         os.W_OK):
        dest = site.getusersitepackages()
    os.makedirs(dest, exist_ok=True)
    # build the new tree beside the destination (same file system), then
    # swap it in: a failure while copying (a full disk) leaves the earlier
    # install whole
    tmp = tempfile.mkdtemp(prefix=".matfit-install-", dir=dest)
    try:
        shutil.copytree(os.path.join(staged, "matfit"), os.path.join(tmp, "matfit"))
        info = os.path.join(tmp, "matfit-%s.dist-info" % version)
        os.mkdir(info)
        with open(os.path.join(info, "METADATA"), "w") as f:
            f.write("Metadata-Version: 2.1\nName: matfit\nVersion: %s\n"
                    "Summary: Material-test recordings to fitted material parameters\n"
                    "Requires-Python: >=3.9\nProvides-Extra: numpy\n"
                    "Requires-Dist: numpy; extra == \"numpy\"\n" % version)
        with open(os.path.join(info, "INSTALLER"), "w") as f:
            f.write("matfit-make\n")
        with open(os.path.join(info, "top_level.txt"), "w") as f:
            f.write("matfit\n")
        lines = []
        for d, _, files in os.walk(tmp):
            for n in sorted(files):
                lines.append(record_line(tmp, os.path.join(d, n)))
        lines.append("%s,," % os.path.relpath(os.path.join(info, "RECORD"), tmp))
        with open(os.path.join(info, "RECORD"), "w") as f:
            f.write("\n".join(lines) + "\n")
        for n in os.listdir(dest):  # the earlier matfit, if any
            if n == "matfit" or (n.startswith("matfit-") and n.endswith(".dist-info")):
                old = os.path.join(dest, n)
                shutil.rmtree(old) if os.path.isdir(old) else os.unlink(old)
        for n in os.listdir(tmp):
            os.rename(os.path.join(tmp, n), os.path.join(dest, n))
    except OSError as e:
        sys.stderr.write("install.py: %s: %s\n" % (dest, e))
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print("installed into", dest)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
