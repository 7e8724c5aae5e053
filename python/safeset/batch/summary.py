"""The batch summary: key figures per job, the CommonRoad verification report, and the
summary files (JSON, CSV, markdown).

Key figures are the deterministic numbers of a result (verdict counts, violations, generator
counts, ...), so two runs of the same jobs have the same figures; times are kept apart.
"""
import csv
import io
import json
import math

ALGORITHMS = (("traditional", "Alg. 6.1"), ("anytime", "Alg. 6.2"))


def key_figures(command, result):
    """The deterministic figures of a parsed result (dict), by command; {} if none are known."""
    if not isinstance(result, dict):
        return {}
    figures = {}
    if command == "traffic":
        for name, _ in ALGORITHMS:
            if name in result:
                totals = result[name]["totals"]
                figures[f"{name}_safe"] = totals["safe_steps"]
                figures[f"{name}_unsafe"] = totals["unsafe_steps"]
        if "comparison" in result:
            figures["agree"] = result["comparison"]["verdicts_agree"]
    elif command == "synth":
        figures["method"] = result.get("method")
        if "safe_set" in result:
            figures["generators"] = len(result["safe_set"]["generators"])
        if "return_step" in result:
            figures["return_step"] = result["return_step"]
        if "certificate" in result:
            figures["certified"] = result["certificate"]["holds"]
    elif command == "reach":
        figures["steps"] = result.get("steps")
        for kind in ("state", "input"):
            check = result.get("constraints", {}).get(kind)
            if check is not None:
                figures[f"{kind}_satisfied"] = check["satisfied"]
    elif command in ("simulate", "mpc"):
        figures["violations"] = result["violations"]["total"]
        figures["runs_with_violation"] = result.get("runs_with_violation")
    return figures


def format_figures(figures):
    return ", ".join(f"{k} {str(v).lower() if isinstance(v, bool) else v}" for k, v in figures.items())


def percentile(values, q):
    """The q-th percentile (0..100) with linear interpolation; None for no values."""
    if not values:
        return None
    ordered = sorted(values)
    position = (len(ordered) - 1) * q / 100.0
    low, high = math.floor(position), math.ceil(position)
    return ordered[low] + (ordered[high] - ordered[low]) * (position - low)


PERCENTILES = (50, 90, 99, 100)


def traffic_report(records, results):
    """The CommonRoad verification report over the traffic jobs that succeeded.

    records: the job records; results: job id -> parsed traffic result. Returns None without
    traffic jobs, else a dict: scenarios, per algorithm {safe_steps, unsafe_steps,
    unsafe_scenarios, verdict_us and total_us percentiles per step}, agreement {compared
    scenarios, agreeing, disagreeing steps}, and unsafe: one row per scenario and deciding
    participant {job, scenario, file, participant, steps [k], intervals [j], algorithms (those
    with exactly these unsafe steps and intervals)}.
    """
    traffic = [r for r in records if r["command"] == "traffic" and r["id"] in results]
    if not traffic:
        return None
    report = {"scenarios": len(traffic), "steps": 0, "algorithms": {}, "agreement": None, "unsafe": []}
    for name, label in ALGORITHMS:
        verdict_us, total_us, safe, unsafe, unsafe_scenarios = [], [], 0, 0, 0
        ran = False
        for record in traffic:
            result = results[record["id"]]
            if name not in result:
                continue
            ran = True
            steps = result[name]["steps"]
            verdict_us += [s["verdict_us"] for s in steps]
            total_us += [s["total_us"] for s in steps]
            safe += result[name]["totals"]["safe_steps"]
            unsafe += result[name]["totals"]["unsafe_steps"]
            unsafe_scenarios += result[name]["totals"]["unsafe_steps"] > 0
            deciding = {}
            for s in steps:
                if s["verdict"] == "unsafe":
                    entry = deciding.setdefault(s["colliding_participant"], {"steps": [], "intervals": []})
                    entry["steps"].append(s["k"])
                    entry["intervals"].append(s["first_colliding_interval"])
            for participant, entry in sorted(deciding.items(), key=lambda item: (item[1]["steps"][0], str(item[0]))):
                row = {"job": record["id"], "scenario": result["scenario"]["benchmark_id"],
                       "file": record["input_name"], "participant": participant, **entry}
                same = next((u for u in report["unsafe"] if {**u, "algorithms": None} == {**row, "algorithms": None}),
                            None)
                if same is not None:
                    same["algorithms"].append(label)
                else:
                    report["unsafe"].append({**row, "algorithms": [label]})
        if ran:
            report["steps"] = max(report["steps"], safe + unsafe)
            report["algorithms"][label] = {
                "safe_steps": safe, "unsafe_steps": unsafe, "unsafe_scenarios": unsafe_scenarios,
                "verdict_us": {f"p{q}": percentile(verdict_us, q) for q in PERCENTILES},
                "total_us": {f"p{q}": percentile(total_us, q) for q in PERCENTILES},
            }
    compared = [results[r["id"]]["comparison"] for r in traffic if "comparison" in results[r["id"]]]
    if compared:
        report["agreement"] = {
            "compared_scenarios": len(compared),
            "agreeing_scenarios": sum(c["verdicts_agree"] for c in compared),
            "compared_steps": sum(c["compared_steps"] for c in compared),
            "disagreeing_steps": sum(len(c["disagreeing_steps"]) for c in compared),
        }
    return report


CSV_COLUMNS = ("id", "command", "input", "status", "exit_code", "key_figures", "seconds", "attempts", "worker",
               "message")


def summary_csv(summary):
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(CSV_COLUMNS)
    for r in summary["jobs"]:
        writer.writerow([r["id"], r["command"], r["input"], r["status"], r["exit_code"],
                         format_figures(r["key_figures"]), _seconds(r["seconds"]), r["attempts"], r["worker"] or "",
                         r["message"] or ""])
    return out.getvalue()


def _seconds(value):
    return "" if value is None else f"{value:.3f}"


def _cell(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def _us(value):
    return "–" if value is None else f"{value:,.0f}"


def summary_markdown(summary):
    counts = summary["counts"]
    lines = [
        f"# safeset batch: {summary['manifest']}",
        "",
        f"{counts['jobs']} jobs: {counts['ok']} ok, {counts['failed']} failed, {counts['lost']} lost, "
        f"{counts['resumed']} kept from an earlier run (--resume); "
        f"{summary['timing']['wall_s']:.1f} s on {summary['cluster']}.",
        "",
        "| job | command | input | status | exit | key figures | s | attempts |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in summary["jobs"]:
        status = r["status"] + ("" if not r["message"] else f": {r['message']}")
        lines.append(f"| {_cell(r['id'])} | {r['command']} | {_cell(r['input_name'])} | {_cell(status)} | "
                     f"{r['exit_code'] if r['exit_code'] is not None else '–'} | {_cell(format_figures(r['key_figures']))} | "
                     f"{_seconds(r['seconds'])} | {r['attempts']} |")
    report = summary.get("traffic")
    if report:
        lines += ["", "## CommonRoad verification", "",
                  f"{report['scenarios']} scenarios, {report['steps']} time steps verified per algorithm.", "",
                  "| algorithm | safe steps | unsafe steps | scenarios with an unsafe step | us per step to the verdict "
                  "p50 / p90 / p99 / max | us per step in all p50 / p90 / p99 / max |",
                  "|---|---|---|---|---|---|"]
        for label, a in report["algorithms"].items():
            v, t = a["verdict_us"], a["total_us"]
            lines.append(f"| {label} | {a['safe_steps']} | {a['unsafe_steps']} | {a['unsafe_scenarios']} | "
                         f"{' / '.join(_us(v[f'p{q}']) for q in PERCENTILES)} | "
                         f"{' / '.join(_us(t[f'p{q}']) for q in PERCENTILES)} |")
        agreement = report["agreement"]
        if agreement:
            lines += ["", f"Alg. 6.1 and Alg. 6.2 agree on {agreement['agreeing_scenarios']} of "
                          f"{agreement['compared_scenarios']} scenarios ({agreement['disagreeing_steps']} of "
                          f"{agreement['compared_steps']} compared steps disagree)."]
        if report["unsafe"]:
            lines += ["", "Unsafe verdicts and the participant that decided them (first colliding interval j):", "",
                      "| scenario | file | algorithms | participant | steps k | intervals j |", "|---|---|---|---|---|---|"]
            for u in report["unsafe"]:
                lines.append(f"| {u['scenario']} | {_cell(u['file'])} | {', '.join(u['algorithms'])} | "
                             f"{u['participant']} | {', '.join(map(str, u['steps']))} | "
                             f"{', '.join(map(str, u['intervals']))} |")
        else:
            lines += ["", "No unsafe verdicts."]
    return "\n".join(lines) + "\n"


def summary_json(summary):
    return json.dumps(summary, indent=2) + "\n"
