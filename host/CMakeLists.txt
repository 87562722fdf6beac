# placeholder until host sources exist
