"""The backends and geometries the report compares: ONE list. Each row is
one `dropref render` configuration; a row runs when this tree's registry
(`dropref backends --json`) has what it needs, and otherwise stays in every
table with "not built in this tree" (a row is never dropped silently).

The rows below are the ones the report gives a role or a geometry of their
own; every other registered backend joins as a row of its own defaults
(variants(ctx)), so a new backend reaches the report without a line here.
"""


class Variant:
    def __init__(self, key, title, args, needs, role=""):
        self.key = key        # file names, CSV
        self.title = title    # the table's words
        self.args = args      # dropref render arguments
        self.needs = needs    # [(option, value)] the help must list
        self.role = role      # "oracle", "physics" or ""

    def missing(self, ctx):
        """None when this tree can render the row, else why not."""
        for option, value in self.needs:
            if value not in ctx.option_values(option):
                return f"not built in this tree (`dropref backends` has no " \
                       f"`{option} {value}`)"
        return None

    def is_gl(self):
        return "gl" in self.args


VARIANTS = [
    Variant("model", "model: the oracle (double, exact sphere outline)",
            ["--backend", "model", "--silhouette", "exact"], [("--backend", "model")],
            role="oracle"),
    Variant("gl-tessellation", "GL: tessellated front hemispheres (the paper)",
            ["--backend", "gl"], [("--backend", "gl")]),
    Variant("gl-impostor", "GL: impostors (no tessellator)",
            ["--backend", "gl", "--geometry", "impostor"],
            [("--backend", "gl"), ("--geometry", "impostor")]),
    Variant("physical", "physical: path-traced physics",
            ["--backend", "physical"], [("--backend", "physical")], role="physics"),
]


def variants(ctx):
    """VARIANTS, then a row for each registered backend none of them
    names."""
    named = {v.args[v.args.index("--backend") + 1] for v in VARIANTS}
    extra = [Variant(b["name"], f"{b['name']}: {b['summary']}", ["--backend", b["name"]],
                     [("--backend", b["name"])])
             for b in ctx.registry() if b["name"] not in named]
    return VARIANTS + extra
