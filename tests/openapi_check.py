#!/usr/bin/python3
"""schema/openapi.json against the OpenAPI 3.0 specification and against the
real service.

1. The document is valid OpenAPI 3.0: checked against the specification's
   own JSON Schema (Debian's openapi-specification package,
   /usr/share/openapi-specification/schemas/v3.0/schema.json), and every
   "$ref" in it resolves.
2. A real `limbmatch serve` (a free loopback port, a temporary data
   directory) is driven through every operation of the document and the
   statuses a client can provoke; each answer's status must be declared for
   its path and method (an undeclared path or method: the Error response),
   its Content-Type among the declared media types, and its JSON body valid
   against the declared schema (OpenAPI's "nullable" read as JSON Schema's
   null type). results.json is checked against schema/results.schema.json
   too, as the document says.

    /usr/bin/python3 tests/openapi_check.py --cli build/limbmatch --source .

Exit 0 when everything holds; otherwise each failure on stderr and exit 1.
"""
import argparse
import copy
import http.client
import json
import os
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import time
import warnings

warnings.filterwarnings("ignore", category=DeprecationWarning)
import jsonschema  # noqa: E402  (after the filter)

OAS_SCHEMA = "/usr/share/openapi-specification/schemas/v3.0/schema.json"
METHODS = ("get", "put", "post", "delete", "options", "head", "patch", "trace")
failures = []


def fail(text):
    failures.append(text)
    print("FAIL: " + text, file=sys.stderr)


# ------------------------------------------------------------ the document

def check_document(doc):
    if not os.path.exists(OAS_SCHEMA):
        fail(f"{OAS_SCHEMA} is missing: install Debian's openapi-specification (scripts/setup.sh)")
    else:
        meta = json.load(open(OAS_SCHEMA))
        cls = jsonschema.validators.validator_for(meta)
        for e in sorted(cls(meta).iter_errors(doc), key=lambda e: list(e.path)):
            fail("openapi.json is not OpenAPI 3.0: /" + "/".join(map(str, e.path)) + ": " + e.message)
    # The specification's schema leaves references unchecked.
    def refs(node, where):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == "$ref" and isinstance(v, str):
                    try:
                        resolve(doc, v)
                    except KeyError:
                        fail(f"openapi.json {where}: $ref {v} resolves to nothing")
                else:
                    refs(v, where + "/" + k)
        elif isinstance(node, list):
            for i, v in enumerate(node):
                refs(v, f"{where}/{i}")
    refs(doc, "")


def resolve(doc, ref):
    if not ref.startswith("#/"):
        raise KeyError(ref)
    node = doc
    for part in ref[2:].split("/"):
        node = node[part.replace("~1", "/").replace("~0", "~")]
    return node


def json_schema(node):
    """An OpenAPI 3.0 Schema Object as plain JSON Schema: nullable: true lets null in."""
    if isinstance(node, list):
        return [json_schema(v) for v in node]
    if not isinstance(node, dict):
        return node
    out = {k: json_schema(v) for k, v in node.items() if k != "nullable"}
    if node.get("nullable") is True:
        if "type" in out:
            out["type"] = [out["type"], "null"]
            if "enum" in out:
                out["enum"] = out["enum"] + [None]
        else:
            out = {"anyOf": [out, {"type": "null"}]}
    return out


# ------------------------------------------------------------ the service

class Service:
    def __init__(self, cli, data, extra=()):
        self.log_path = data + ".log"
        self.log = open(self.log_path, "w+")
        self.proc = subprocess.Popen([cli, "serve", "--data", data, "--port", "0", "--quiet", *extra],
                                     stdout=self.log, stderr=self.log)
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            self.log.seek(0)
            m = re.search(r"serving on http://127\.0\.0\.1:(\d+)", self.log.read())
            if m:
                self.port = int(m.group(1))
                return
            time.sleep(0.01)
        self.stop()
        raise RuntimeError("the service did not start: " + open(self.log_path).read())

    def stop(self):
        self.proc.kill()
        self.proc.wait()

    def call(self, method, path, body=None, content_type="application/json", headers=None):
        conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=30)
        h = dict(headers or {})
        if body is not None:
            h["Content-Type"] = content_type
        conn.request(method, path, body=body, headers=h)
        r = conn.getresponse()
        answer = (r.status, r.getheader("Content-Type", ""), r.read())
        conn.close()
        return answer


class Checker:
    """Checks answers against the document; remembers which operations answered 2xx."""

    def __init__(self, doc, results_schema):
        self.doc = doc
        self.converted = json_schema(doc)
        self.results_schema = results_schema
        self.succeeded = set()
        self.templates = []
        for template in doc["paths"]:
            pattern = "^" + re.sub(r"\\\{[^/]+?\\\}", "[^/]+", re.escape(template)) + "$"
            self.templates.append((template.count("{"), template, re.compile(pattern)))
        self.templates.sort()  # literal paths before templated ones

    def operation(self, method, path):
        bare = path.split("?")[0]
        for _, template, pattern in self.templates:
            if pattern.match(bare):
                return template, self.doc["paths"][template].get(method.lower())
        return None, None

    def validate(self, schema, instance, what):
        root = dict(self.converted)
        root["$ref"] = "#/x-check"
        root["x-check"] = schema
        validator = jsonschema.Draft4Validator(schema, resolver=jsonschema.RefResolver("", root))
        try:
            errors = sorted(validator.iter_errors(instance), key=lambda e: list(e.path))
        except jsonschema.exceptions.RefResolutionError as e:
            return fail(f"{what}: the schema's reference does not resolve: {e}")
        for e in errors[:3]:
            fail(f"{what}: body /" + "/".join(map(str, e.path)) + ": " + e.message)

    def check(self, method, path, answer, expect=None):
        status, content_type, body = answer
        what = f"{method} {path} -> {status}"
        if expect is not None and status != expect:
            fail(f"{what}: expected {expect}: {body[:300]!r}")
        template, op = self.operation(method, path)
        if op is None:
            # No such operation: the service's 404 or 405, an Error.
            if status not in (404, 405):
                fail(f"{what}: neither path nor method is in the document, yet not 404/405")
            response = self.doc["components"]["responses"]["Error"]
        else:
            responses = op["responses"]
            response = responses.get(str(status), responses.get("default"))
            if response is None:
                fail(f"{what}: status {status} is not declared for {method.upper()} {template}")
                return
            if "$ref" in response:
                response = resolve(self.doc, response["$ref"])
            if 200 <= status < 300:
                self.succeeded.add((template, method.lower()))
        content = response.get("content")
        if not content:
            if body:
                fail(f"{what}: a body where the document declares none")
            return
        media = content_type.split(";")[0].strip()
        if media not in content:
            fail(f"{what}: Content-Type {content_type!r} is not among {sorted(content)}")
            return
        if media != "application/json":
            return
        try:
            instance = json.loads(body)
        except ValueError as e:
            fail(f"{what}: the body is not JSON: {e}")
            return
        schema = content[media].get("schema")
        if schema is not None:
            self.validate(json_schema(schema), instance, what)
        return instance


def wait_status(svc, job_id, waiting, seconds=60):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        status, _, body = svc.call("GET", "/v1/jobs/" + job_id)
        job = json.loads(body)
        if job["status"] not in waiting:
            return job
        time.sleep(0.02)
    raise RuntimeError(f"job {job_id} still {job['status']}")


def drive(cli, source, check, tmp):
    problems = pathlib.Path(source) / "problems"
    limb = (problems / "sys_h.json").read_bytes()
    swing = (problems / "sys_h_swing.json").read_bytes()
    small = (problems / "sys_h_full.json").read_bytes()
    grid = json.loads((problems / "sys_h_kinematic_grid.json").read_text())
    long_job = copy.deepcopy(grid)
    long_job["search"]["position_step"] = 0.01
    long_job["search"]["max_points"] = 1e14
    long_job = json.dumps(long_job).encode()
    capped = copy.deepcopy(grid)
    capped["search"]["max_points"] = 10
    capped = json.dumps(capped).encode()
    unknown = "/v1/jobs/00000000-0000-4000-8000-000000000000"

    svc = Service(cli, os.path.join(tmp, "data"),
                  ["--max-running", "1", "--max-queue", "2", "--max-points", "1e15",
                   "--max-body-bytes", "100000"])
    try:
        c = lambda method, path, expect, **kw: check.check(method, path, svc.call(method, path, **kw), expect)
        c("GET", "/v1/health", 200)
        c("GET", "/v1/version", 200)
        for path, body in (("/v1/coeffs", limb), ("/v1/modes?gravity=9.5", limb),
                           ("/v1/simulate", swing), ("/v1/simulate?path=coefficients", swing),
                           ("/v1/validate", small)):
            c("POST", path, 200, body=body)
            c("POST", path, 400, body=b"{\"limbmatch\": ")
            c("POST", path, 415, body=body, content_type="text/plain")
            c("POST", path, 413, body=b" " * 200000)
        c("POST", "/v1/coeffs", 400, body=b"{\"thigh\": 1}")
        c("POST", "/v1/modes?gravity=-1", 400, body=limb)
        c("POST", "/v1/simulate?path=sideways", 400, body=swing)
        c("GET", "/v1/simulate", 405)
        c("PUT", "/v1/health", 405, body=b"")

        # A job to its end, its files and the list.
        done = check.check("POST", "/v1/jobs", svc.call("POST", "/v1/jobs", body=small), 202)["id"]
        wait_status(svc, done, ("queued", "running"))
        c("GET", "/v1/jobs/" + done, 200)
        status, content_type, body = svc.call("GET", f"/v1/jobs/{done}/results")
        check.check("GET", f"/v1/jobs/{done}/results", (status, content_type, body), 200)
        check.validate_results(json.loads(body), f"GET /v1/jobs/{done}/results")
        files = json.loads(svc.call("GET", "/v1/jobs/" + done)[2])["files"]
        for name in files:
            c("GET", f"/v1/jobs/{done}/files/{name}", 200)
        c("GET", f"/v1/jobs/{done}/files/jobs.sqlite", 404)
        c("GET", "/v1/jobs", 200)
        c("GET", "/v1/jobs?status=done&limit=1", 200)
        c("GET", "/v1/jobs?status=finished", 400)
        c("GET", "/v1/jobs?limit=0", 400)
        c("DELETE", "/v1/jobs/" + done, 409)
        c("GET", unknown, 404)
        c("GET", unknown + "/results", 404)
        c("DELETE", unknown, 404)
        c("GET", "/v1/jobs/12", 404)
        c("GET", "/v2/health", 404)
        c("DELETE", "/v1/jobs", 405)

        # Refusals of a job.
        c("POST", "/v1/jobs", 400, body=b"{\"limbmatch\": 1}")
        c("POST", "/v1/jobs", 400, body=b"[1, 2]")
        c("POST", "/v1/jobs", 415, body=small, content_type="text/plain")
        c("POST", "/v1/jobs", 413, body=b" " * 200000)
        c("POST", "/v1/jobs", 422, body=capped)

        # A running job, the queue full, cancellation.
        running = check.check("POST", "/v1/jobs", svc.call("POST", "/v1/jobs", body=long_job), 202)["id"]
        wait_status(svc, running, ("queued",))
        c("GET", "/v1/jobs/" + running, 200)
        c("GET", f"/v1/jobs/{running}/results", 409)
        queued = [check.check("POST", "/v1/jobs", svc.call("POST", "/v1/jobs", body=small), 202)["id"]
                  for _ in range(2)]
        c("POST", "/v1/jobs", 429, body=small)
        c("GET", "/v1/jobs?status=queued", 200)
        c("DELETE", "/v1/jobs/" + queued[0], 200)
        c("DELETE", "/v1/jobs/" + running, 200)
        c("GET", "/v1/jobs/" + running, 200)
        c("GET", f"/v1/jobs/{running}/files/designs.csv", 409)
    finally:
        svc.stop()

    # With a token: 401 without it, 200 with it.
    token_file = os.path.join(tmp, "token")
    pathlib.Path(token_file).write_text("s3cret\n")
    svc = Service(cli, os.path.join(tmp, "token_data"), ["--token-file", token_file])
    try:
        check.check("GET", "/v1/health", svc.call("GET", "/v1/health"), 401)
        check.check("POST", "/v1/jobs", svc.call("POST", "/v1/jobs", body=small), 401)
        check.check("GET", "/v1/health",
                    svc.call("GET", "/v1/health", headers={"Authorization": "Bearer s3cret"}), 200)
    finally:
        svc.stop()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", required=True, help="the limbmatch program")
    parser.add_argument("--source", required=True, help="the source tree")
    args = parser.parse_args()
    schema_dir = pathlib.Path(args.source) / "schema"
    doc = json.loads((schema_dir / "openapi.json").read_text())
    check_document(doc)

    results_schema = json.loads((schema_dir / "results.schema.json").read_text())
    store = {}
    for other in schema_dir.glob("*.schema.json"):
        s = json.loads(other.read_text())
        store[s["$id"]] = s
    checker = Checker(doc, results_schema)

    def validate_results(instance, what):
        cls = jsonschema.validators.validator_for(results_schema)
        resolver = jsonschema.RefResolver.from_schema(results_schema, store=store)
        for e in list(cls(results_schema, resolver=resolver).iter_errors(instance))[:3]:
            fail(f"{what}: results.schema.json: /" + "/".join(map(str, e.path)) + ": " + e.message)
    checker.validate_results = validate_results

    tmp = tempfile.mkdtemp(prefix="limbmatch_openapi_")
    try:
        drive(args.cli, args.source, checker, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    for template, ops in doc["paths"].items():
        for method in ops:
            if method in METHODS and (template, method) not in checker.succeeded:
                fail(f"{method.upper()} {template}: no request answered with success")
    if failures:
        print(f"{len(failures)} failure(s)", file=sys.stderr)
        return 1
    print(f"openapi.json: valid OpenAPI 3.0; {len(checker.succeeded)} operations answered as documented")
    return 0


if __name__ == "__main__":
    sys.exit(main())
