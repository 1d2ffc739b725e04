"""``python -m railbridge.studies.calibrate [a] [b] [c]``: the validation protocol's cases
(all three by default), the calibrations' JSON on standard output, progress on standard
error; a case that is not one of them is refused in one line, as the command line refuses
it (``railbridge field calibrate --protocol``, which also stores the model's runs)."""

import json
import sys

from railbridge.errors import InputError
from railbridge.studies.calibrate.model import TrestleModel
from railbridge.studies.calibrate.protocol import validation_protocol

chosen = tuple(sys.argv[1:]) or ("a", "b", "c")
for case in chosen:
    if case not in ("a", "b", "c"):
        print(f"railbridge: error: {InputError('case', case, 'a, b or c')}", file=sys.stderr)
        sys.exit(2)
trestle = TrestleModel(progress=lambda text: print(text, file=sys.stderr, flush=True))
done = validation_protocol(trestle, cases=chosen)
print(json.dumps([c.as_dict() for c in done], indent=1))
