# entrain_dem_contact: the stateless contact law (header-only), called by every force pass.
entrain_part_headers(entrain_dem_contact dem/contact DEPENDS entrain_common)
