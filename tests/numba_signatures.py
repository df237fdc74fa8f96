"""The Numba kernels a process compiled, counted: for the suite's report (``tests/conftest.py``,
``ATTRITION_NUMBA_REPORT``) and for the signature-count test, which runs the pipeline's verbs
in a fresh process (``tests/conveying/test_compiled_signatures.py``).

``python numba_signatures.py '<JSON list of argv lists>'`` runs each ``attrition`` verb in this
process, in order, then prints :func:`compiled_signatures` as JSON on the last line of stdout.
"""

from __future__ import annotations

import json
import sys


def compiled_signatures() -> dict[str, dict[str, int]]:
    """Each loaded Numba kernel of the package: its signatures in this process, how many were
    compiled here (cache misses) and how many were loaded from the on-disk cache (hits)."""
    from numba.core.registry import CPUDispatcher

    report: dict[str, dict[str, int]] = {}
    for name, module in list(sys.modules.items()):
        if not name.startswith("attrition") or module is None:
            continue
        for attribute, value in vars(module).items():
            if isinstance(value, CPUDispatcher) and value.__module__ == name:
                report[f"{name}.{attribute}"] = {
                    "signatures": len(value.signatures),
                    "compiled": sum(value._cache_misses.values()),
                    "from_cache": sum(value._cache_hits.values()),
                }
    return report


if __name__ == "__main__":
    from attrition.cli import main

    for argv in json.loads(sys.argv[1]):
        status = main(argv)
        if status:
            sys.exit(f"attrition {' '.join(argv[:1])} exited with {status}")
    print(json.dumps(compiled_signatures(), sort_keys=True))
