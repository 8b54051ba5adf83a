"""Documentation generated from the engine's declarations (each the one source of truth).

``python -m railcorr.docs`` prints the parameter table that ``docs/model.md`` carries between the
markers ``<!-- parameters:begin -->`` and ``<!-- parameters:end -->`` (from the scenario
schema); ``python -m railcorr.docs variables`` the table of a passage's recorded variables that
``docs/user-guide.md`` carries between ``<!-- variables:begin -->`` and ``<!-- variables:end
-->`` (from the engine's output declaration). Tests keep both equal.
"""

from __future__ import annotations

from railcorr.scenario import schema


def _value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def parameter_table() -> str:
    """Every scenario parameter: key, paper symbol, default, unit, allowed values, meaning."""
    lines = []
    for sec in schema():
        lines.append(f"**[{sec['key']}]** — {sec['doc']}")
        lines.append("")
        lines.append("| key | symbol | default | unit | allowed | meaning and source |")
        lines.append("| --- | --- | --- | --- | --- | --- |")
        for f in sec["fields"]:
            doc = f["doc"].replace("|", "\\|")
            lines.append(
                f"| `{f['name']}` | {f['symbol']} | {_value(f['default'])} | {f['unit']} | "
                f"{f['allowed']} | {doc} |"
            )
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def variables_table() -> str:
    """Every recorded history of a passage: name, dims, unit, description (engine order)."""
    from railcorr.passage import outputs

    lines = ["| variable | dims | unit | what it is |", "| --- | --- | --- | --- |"]
    for o in outputs():
        dims = ", ".join(["time", *o["dims"]])
        desc = o["description"].replace("|", "\\|")
        lines.append(f"| `{o['name']}` | {dims} | {o['unit']} | {desc} |")
    return "\n".join(lines) + "\n"


def wear_variables_table() -> str:
    """Every field of an evolution's wear as the engine declares it (``wear_outputs``): name,
    dims (with ``passage`` for a field kept per passage), unit, description; a per-patch field's
    sum over the wheel's patches on the row after it."""
    from railcorr.evolution import wear_outputs

    lines = ["| variable | dims | unit | what it is |", "| --- | --- | --- | --- |"]
    for o in wear_outputs():
        dims = ["passage", *o["dims"]] if o["per_passage"] else list(o["dims"])
        rows = [(o["name"], dims, o["description"])]
        if o["patch_sum"]:
            rows.append((o["patch_sum"][0], [d for d in dims if d != "patch"], o["patch_sum"][1]))
        for name, d, desc in rows:
            desc = desc.replace("|", "\\|")
            lines.append(f"| `{name}` | {', '.join(d)} | {o['unit']} | {desc} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    import sys

    if sys.argv[1:] == ["variables"]:
        print(variables_table(), end="")
    elif sys.argv[1:] == ["wear-variables"]:
        print(wear_variables_table(), end="")
    else:
        print(parameter_table(), end="")
