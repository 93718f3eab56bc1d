#!/usr/bin/python3
"""Validates a JSON document against a JSON Schema (draft 2020-12), with the
other schemas of schema/ available to $ref by their $id. Exit 0 if valid,
1 with the first error on stderr if not."""
import json
import pathlib
import sys
import warnings

warnings.filterwarnings("ignore", category=DeprecationWarning)
import jsonschema  # noqa: E402  (after the filter)

schema_path, instance_path = sys.argv[1], sys.argv[2]
schema = json.load(open(schema_path))
store = {}
for other in pathlib.Path(schema_path).parent.glob("*.schema.json"):
    s = json.load(open(other))
    store[s["$id"]] = s
cls = jsonschema.validators.validator_for(schema)
cls.check_schema(schema)
resolver = jsonschema.RefResolver.from_schema(schema, store=store)
errors = sorted(cls(schema, resolver=resolver).iter_errors(json.load(open(instance_path))),
                key=lambda e: list(e.path))
if errors:
    e = errors[0]
    print("/".join(str(p) for p in e.path) + ": " + e.message, file=sys.stderr)
    sys.exit(1)
