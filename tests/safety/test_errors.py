from motiontree.safety.errors import SafetyConfigError, SafetyError


def test_config_error_names_owner_field_and_reason() -> None:
    e = SafetyConfigError("SafetyLimits", "force_limit_n", "must be > 0")
    assert isinstance(e, SafetyError) and isinstance(e, ValueError)
    assert (e.owner, e.field, e.reason) == ("SafetyLimits", "force_limit_n", "must be > 0")
    assert str(e) == "SafetyLimits: field 'force_limit_n': must be > 0"
