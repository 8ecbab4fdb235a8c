#pragma once
// Output adaptation (thesis section 6.5.1): the two blur levels the user picks for
// this screen, kept in the user's settings (QSettings, group "sdof"), never in a
// project file. CalibrationDialog lets the user pick them by eye: the least blur that
// is clearly not sharp, and the least difference between two blurs that can be seen.
// GUI thread only.

#include <QDialog>
#include <QImage>
#include <QSettings>
#include <QString>

#include "instruments/sdof/blur_function.h"

class QLabel;
class QSlider;

namespace fovea::instruments::sdof {

// Missing keys give 0 (not calibrated). A stored value that is not a number of pixels
// in [0, 64] is ignored (0) and described in *problem, if given.
Calibration load_calibration(QSettings& settings, QString* problem = nullptr);
void save_calibration(QSettings& settings, const Calibration& calibration);

class CalibrationDialog : public QDialog {
    Q_OBJECT
  public:
    explicit CalibrationDialog(const Calibration& start, QWidget* parent = nullptr);

    Calibration calibration() const;

  private:
    void refresh();
    QImage sample(float blur) const;

    QImage sharp_sample_;
    QSlider* visible_ = nullptr;     // objectName "min_visible_blur", quarter pixels
    QSlider* difference_ = nullptr;  // objectName "min_blur_difference", quarter pixels
    QLabel* visible_text_ = nullptr;
    QLabel* difference_text_ = nullptr;
    QLabel* previews_[4] = {};
};

}  // namespace fovea::instruments::sdof
