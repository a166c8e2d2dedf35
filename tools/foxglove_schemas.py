"""src/tdcbim/data/foxglove_schemas.json: Foxglove's official JSON Schemas, as published.

The schemas are those of the npm package @foxglove/schemas (Foxglove's own, MIT; made from
github.com/foxglove/foxglove-sdk, schemas/jsonschema), at the version and integrity
pinned below, copied verbatim from its dist/jsonschema/index.js for the message types the
trace logs use. To bring them again (or another version, after changing the pins):

    npm pack @foxglove/schemas@2.1.0
    python tools/foxglove_schemas.py foxglove-schemas-2.1.0.tgz > src/tdcbim/data/foxglove_schemas.json

The tarball must have the pinned integrity (npm's sha512), or nothing is written.
"""

from __future__ import annotations

import base64
import hashlib
import json
import re
import sys
import tarfile

PACKAGE, VERSION = "@foxglove/schemas", "2.1.0"
INTEGRITY = "sha512-Av19oG2AdRG5k/36iR/44bRrQB8fI7B5kad1gamXg9morMzklYlhl9+s578eXCR/V8RIeUo+zoUIf1UUt6gyZQ=="
TYPES = ("Log", "PoseInFrame", "SceneUpdate")  # what the trace logs write (foxglove.<type>)


def extract(tarball: str) -> dict:
    data = open(tarball, "rb").read()
    integrity = "sha512-" + base64.b64encode(hashlib.sha512(data).digest()).decode()
    if integrity != INTEGRITY:
        raise SystemExit(f"{tarball}: integrity {integrity}, not the pinned {INTEGRITY}")
    with tarfile.open(tarball) as tar:
        meta = json.load(tar.extractfile("package/package.json"))
        js = tar.extractfile("package/dist/jsonschema/index.js").read().decode()
    if (meta["name"], meta["version"]) != (PACKAGE, VERSION):
        raise SystemExit(f"{tarball}: holds {meta['name']} {meta['version']}, not {PACKAGE} {VERSION}")
    # each schema is `exports.<Type> = {JSON};` on lines of its own
    found = {name: json.loads(body) for name, body in re.findall(r"^exports\.(\w+) = (\{.*?^\});$", js, re.M | re.S)}
    return {
        "source": f"{PACKAGE} {VERSION} (npm, {INTEGRITY}), dist/jsonschema/index.js, verbatim",
        "license": f"MIT, {meta['author']['name']} ({PACKAGE})",
        "made_by": "tools/foxglove_schemas.py",
        "schemas": {found[t]["title"]: found[t] for t in TYPES},
    }


if __name__ == "__main__":
    sys.stdout.write(json.dumps(extract(sys.argv[1]), indent=1) + "\n")
