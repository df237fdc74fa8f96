# Named input functions of the documentation site (functions only; the rule in docs.smk).
import glob


def docs_sources(wildcards):
    """What the site is made of: its pages, and the code, schema and rules it documents."""
    return sorted(
        {
            *glob.glob("docs/**/*.md", recursive=True),
            *glob.glob("docs/**/*.rst", recursive=True),
            *glob.glob("docs/**/*.py", recursive=True),
            *glob.glob("src/attrition/**/*.py", recursive=True),
            *glob.glob("workflow/rules/*.smk", recursive=True),
            "config/schema.yaml",
            "config/config.yaml",
            "data/literature/README.md",
        }
    )


def docs_scene(wildcards):
    """The size of the study whose figures the site shows, for their captions."""
    scene, development = config["dem"]["scene"], config["conveying"]["development"]
    return (
        f"{scene['n_particles']} particles in {scene['pipe_length']:g} m of pipe, developed "
        f"for {development['duration']:g} s"
    )
