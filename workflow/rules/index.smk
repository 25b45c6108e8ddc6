# figures/README.md: the list of every target with its picture, caption, notebook and
# provenance (rebuilt whenever a target's provenance record changes).
rule figures_index:
    input:
        script="workflow/scripts/figures_index.py",
        provenance=[provenance(t) for t in config["targets"]],
        tables=[str(FIGURES / o) for t in config["targets"] for o in entry(t)["outputs"]
                if o.endswith(".md")],
    output:
        "figures/README.md",
    params:
        python=PYTHON,
        config=CONFIGFILE,
        targets=config["targets"],
    log:
        "results/logs/figures_index.log",
    shell:
        "{params.python} {input.script} --config {params.config} --out {output} 2> {log}"
