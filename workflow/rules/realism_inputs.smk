# Named input functions of the realism stage (functions only; rules in realism.smk). A contact
# choice is a {contact} wildcard: kn<k_n in N/m> (linear springs of that stiffness, k_t/k_n as
# dem.scene's) or hertz (the Hertz-Mindlin law of dem.contact.hertz). A bend starts from the
# study's developed state (its soft springs carried over, {start} '') or from a development at
# its own contact ({start} '_own').

from types import SimpleNamespace

from attrition.conveying.development import run_time_step
from attrition.dem.scene import ContactLaw
from attrition.io.settings import DemSettings, section


def contact_label(stiffness):
    """The {contact} of a linear stiffness (N/m): 1e5 -> 'kn100000'."""
    return f"kn{float(stiffness):.0f}"


def paper_contact():
    """The {contact} of the study's own springs (dem.scene.stiffness_normal)."""
    return contact_label(config["dem"]["scene"]["stiffness_normal"])


def contact_settings(wildcards, bend=False):
    """What {contact} (and {U}) set in a rule's settings: the law, and for the linear law the
    stiffnesses (k_t/k_n kept)."""
    changes = velocity_settings(wildcards, bend=bend)
    if wildcards.contact == "hertz":
        changes["dem.contact.law"] = "hertz"
        return changes
    scene = config["dem"]["scene"]
    k_n = float(wildcards.contact[2:])
    ratio = float(scene["stiffness_tangential"]) / float(scene["stiffness_normal"])
    changes["dem.contact.law"] = "linear"
    changes["dem.scene.stiffness_normal"] = k_n
    changes["dem.scene.stiffness_tangential"] = k_n * ratio
    return changes


def contact_bend_settings(wildcards):
    return contact_settings(wildcards, bend=True)


def _contact_law(contact):
    """The typed (dem.scene, contact law) of a {contact}."""
    changed = copy.deepcopy(config)
    chosen = SimpleNamespace(contact=contact, U=study_velocity())
    for path, value in contact_settings(chosen).items():
        _set_at(changed, path, value)
    dem = section(changed, "dem", DemSettings, source="config")
    return dem.scene, ContactLaw.from_settings(dem)


def contact_time_step(wildcards):
    """The DEM step of a run at {contact}: run_time_step of its springs and restitution."""
    scene, law = _contact_law(wildcards.contact)
    return run_time_step(scene, float(wildcards.e), law=law)


def contact_developed_file(contact, U, e, seed):
    return expand(
        rules.develop_contact.output.nc, contact=contact, U=U, e=e, seed=seed
    )[0]


def contact_bend_start(wildcards):
    """The developed state a realism bend starts from: its own development ('_own') or the
    study's."""
    if wildcards.start == "_own":
        return contact_developed_file(
            wildcards.contact, wildcards.U, wildcards.e, wildcards.seed
        )
    return developed_file(wildcards.U, wildcards.e, wildcards.seed)


def contact_bend_file(contact, start, U, e, seed):
    """A realism bend; the study's own bend where the contact is the study's."""
    if contact == paper_contact() and start == "" and U == study_velocity():
        return bend_file(U, e, seed)
    return expand(
        rules.bend_contact.output.nc, contact=contact, start=start, U=U, e=e, seed=seed
    )[0]


def realism_choices():
    """(contact, start) of every contact choice of the stage."""
    section_ = config["realism"]
    choices = [(contact_label(k), "") for k in section_["stiffnesses"]]
    if section_["hertz"]:
        choices.append(("hertz", ""))
    choices += [(contact_label(k), "_own") for k in section_["developed_stiffnesses"]]
    return choices


def realism_runs():
    """(contact + start, bend file, developed file) of every run of the stage."""
    section_ = config["realism"]
    U = velocity_label(section_["velocity"])
    runs = []
    for contact, start in realism_choices():
        for e in section_["restitutions"]:
            for seed in section_["seeds"]:
                developed = (
                    contact_developed_file(contact, U, e, seed)
                    if start == "_own"
                    else developed_file(U, e, seed)
                )
                runs.append(
                    (
                        contact + start,
                        contact_bend_file(contact, start, U, e, seed),
                        developed,
                    )
                )
    return runs


def realism_bends(wildcards):
    return [bend for _, bend, _ in realism_runs()]


def realism_developed(wildcards):
    return [developed for _, _, developed in realism_runs()]


def realism_contacts(wildcards):
    return " ".join(contact for contact, _, _ in realism_runs())


def stiff_sweep_runs():
    """(U, e, seed) of every point of the stiff sweep, and its {contact}."""
    sweep = config["realism"]["sweep"]
    contact = contact_label(sweep["stiffness"])
    runs = [
        (velocity_label(U), e, seed)
        for U in sweep["velocities"]
        for e in sweep["restitutions"]
        for seed in sweep["seeds"]
    ]
    return contact, runs


def stiff_sweep_bends(wildcards):
    contact, runs = stiff_sweep_runs()
    return [contact_bend_file(contact, "_own", U, e, seed) for U, e, seed in runs]


def stiff_sweep_developed(wildcards):
    contact, runs = stiff_sweep_runs()
    return [contact_developed_file(contact, U, e, seed) for U, e, seed in runs]


def realism_targets(wildcards):
    return [rules.realism_summary.output.nc, rules.realism_figure.output.png]


def sweep_stiff_targets(wildcards):
    return [rules.stiff_sweep_summary.output.nc, rules.stiff_sweep_laws.output.nc]
