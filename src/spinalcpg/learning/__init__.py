"""Online learning behind the competence gate (``spinalcpg learn``)."""
