# The study's configuration, checked before any job is planned (Snakefile: included first).
# A user's --configfile replaces the default instead of being merged over it: a key the
# user's file leaves out is an error, never config/config.yaml's value (N = 256) in silence.
# Later --configfile files still overlay the first, and --config KEY=VALUE overrides all.
if workflow.overwrite_configfiles:
    import yaml
    from snakemake.utils import update_config
    config.clear()
    for path in workflow.overwrite_configfiles:
        with open(path) as f:
            update_config(config, yaml.safe_load(f) or {})
    update_config(config, workflow.overwrite_config)

# A misspelled section is named as the user wrote it ("sheer: did you mean shear?"), before
# the schema's own message about the section it then lacks.
def check_top_level_keys(cfg):
    import difflib
    import os
    import yaml
    with open(os.path.join(workflow.basedir, "config", "schema.yaml")) as f:
        known = list(yaml.safe_load(f)["properties"])
    for key in cfg:
        if key not in known:
            near = difflib.get_close_matches(key, known, n=1)
            raise ValueError("config: unknown section '%s'%s (known: %s)"
                             % (key, " (did you mean '%s'?)" % near[0] if near else "", ", ".join(known)))

check_top_level_keys(config)
validate(config, "../config/schema.yaml")

# Ranges the schema cannot say (densities are strings, for exact paths): every phi of the
# config strictly between 0 and close packing, named by its key.
def check_densities(node, where="config"):
    if isinstance(node, dict):
        for key, value in node.items():
            if key == "phi":
                for p in value if isinstance(value, list) else [value]:
                    if not 0 < float(p) < 0.7405:
                        raise ValueError("%s.phi %s is outside (0, 0.7405): no sphere packing is that dense"
                                         % (where, p) if float(p) > 0 else "%s.phi %s is not a density above 0" % (where, p))
            else:
                check_densities(value, "%s.%s" % (where, key))
    elif isinstance(node, list):
        for k, item in enumerate(node):
            check_densities(item, "%s[%d]" % (where, k))

check_densities(config)
