// The lesson panel (see lessonpanel.hpp).
#include "lesson/lessonpanel.hpp"

#include "lesson/lessonsession.hpp"
#include "lesson/lessontext.hpp"
#include "qtext.hpp"

#include <QAbstractButton>
#include <QButtonGroup>
#include <QGridLayout>
#include <QFormLayout>
#include <QGroupBox>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QSignalBlocker>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QScrollArea>
#include <QTimer>
#include <QVBoxLayout>

namespace hsui {

namespace {
QLabel* wrappedLabel(QWidget* parent)
{
    auto* label = new QLabel(parent);
    label->setWordWrap(true);
    label->setTextInteractionFlags(Qt::TextSelectableByMouse);
    label->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    return label;
}
} // namespace

LessonPanel::LessonPanel(LessonSession& session, QWidget* parent) : QWidget(parent), m_session(session)
{
    // The step scrolls; the buttons that move between steps stay in sight under it.
    auto* outer = new QVBoxLayout(this);
    outer->setContentsMargins(4, 4, 4, 4);
    auto* scroll = m_scroll = new QScrollArea(this);
    scroll->setWidgetResizable(true);
    scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    scroll->setFrameShape(QFrame::NoFrame);
    auto* page = new QWidget(scroll);
    auto* column = new QVBoxLayout(page);
    column->setContentsMargins(2, 2, 2, 2);
    scroll->setWidget(page);
    outer->addWidget(scroll, 1);

    m_lessonTitle = wrappedLabel(page);
    QFont titleFont = m_lessonTitle->font();
    titleFont.setBold(true);
    titleFont.setPointSizeF(titleFont.pointSizeF() * 1.15);
    m_lessonTitle->setFont(titleFont);
    m_heading = wrappedLabel(page);
    QFont headingFont = m_heading->font();
    headingFont.setBold(true);
    m_heading->setFont(headingFont);
    m_text = wrappedLabel(page);
    column->addWidget(m_lessonTitle);
    // The report's fields of the whole lesson: the student's name and the date.
    m_studentBox = new QGroupBox(tr("Your report"), page);
    auto* studentForm = new QFormLayout(m_studentBox);
    m_name = new QLineEdit(m_studentBox);
    m_name->setPlaceholderText(tr("your name"));
    m_date = new QLineEdit(m_studentBox);
    studentForm->addRow(tr("Name"), m_name);
    studentForm->addRow(tr("Date"), m_date);
    connect(m_name, &QLineEdit::textEdited, &m_session, &LessonSession::setStudentName);
    connect(m_date, &QLineEdit::textEdited, &m_session, &LessonSession::setStudentDate);
    column->addWidget(m_studentBox);
    column->addWidget(m_heading);
    column->addWidget(m_text);

    // The prediction, asked before the run.
    m_predictBox = new QGroupBox(tr("Your prediction"), page);
    auto* predictColumn = new QVBoxLayout(m_predictBox);
    m_question = wrappedLabel(m_predictBox);
    predictColumn->addWidget(m_question);
    m_choiceColumn = new QVBoxLayout;
    predictColumn->addLayout(m_choiceColumn);
    m_choices = new QButtonGroup(this);
    connect(m_choices, &QButtonGroup::idClicked, &m_session, &LessonSession::setPrediction);
    column->addWidget(m_predictBox);

    m_start = new QPushButton(tr("Start the first lesson"), page);
    connect(m_start, &QPushButton::clicked, this, &LessonPanel::startWanted);
    column->addWidget(m_start);
    m_run = new QPushButton(tr("Run this step"), page);
    m_run->setToolTip(tr("Set the step up, run it at full speed and put the cursor where the step says"));
    connect(m_run, &QPushButton::clicked, &m_session, &LessonSession::run);
    column->addWidget(m_run);
    m_status = wrappedLabel(page);
    column->addWidget(m_status);

    // After the run: the answer, the explanation, the checks and the cursor.
    m_results = new QWidget(page);
    auto* results = new QVBoxLayout(m_results);
    results->setContentsMargins(0, 0, 0, 0);
    m_answer = wrappedLabel(m_results);
    m_explain = wrappedLabel(m_results);
    m_checks = wrappedLabel(m_results);
    m_checks->setTextFormat(Qt::RichText);
    m_seek = wrappedLabel(m_results);
    for (QLabel* label : {m_answer, m_explain, m_checks, m_seek})
        results->addWidget(label);
    column->addWidget(m_results);
    // The student's own explanation of the step, for the report.
    m_ownLabel = wrappedLabel(page);
    m_ownLabel->setText(tr("<b>Your explanation</b> (goes into the report):"));
    m_ownExplanation = new QPlainTextEdit(page);
    m_ownExplanation->setPlaceholderText(tr("What did you see, and why does it happen?"));
    m_ownExplanation->setTabChangesFocus(true);
    m_ownExplanation->setFixedHeight(m_ownExplanation->fontMetrics().lineSpacing() * 4 + 12);
    connect(m_ownExplanation, &QPlainTextEdit::textChanged, this, [this] {
        if (m_session.isOpen())
            m_session.setExplanation(m_session.stepIndex(), m_ownExplanation->toPlainText());
    });
    column->addWidget(m_ownLabel);
    column->addWidget(m_ownExplanation);
    column->addStretch(1);

    auto* buttons = new QGridLayout;
    m_back = new QPushButton(tr("< Back"), this);
    m_next = new QPushButton(tr("Next >"), this);
    m_restart = new QPushButton(tr("Restart"), this);
    m_restart->setToolTip(tr("Back to the first step; every prediction and result is cleared"));
    m_explore = new QPushButton(tr("Let me explore"), this);
    m_explore->setToolTip(tr("Leave the lesson and keep its setup: change the parameters and run freely"));
    buttons->addWidget(m_back, 0, 0);
    buttons->addWidget(m_next, 0, 1);
    buttons->addWidget(m_restart, 1, 0);
    buttons->addWidget(m_explore, 1, 1);
    outer->addLayout(buttons);
    connect(m_back, &QPushButton::clicked, &m_session, &LessonSession::back);
    connect(m_next, &QPushButton::clicked, &m_session, &LessonSession::next);
    connect(m_restart, &QPushButton::clicked, &m_session, &LessonSession::restart);
    connect(m_explore, &QPushButton::clicked, &m_session, &LessonSession::explore);

    connect(&m_session, &LessonSession::stepChanged, this, &LessonPanel::showStep);
    connect(&m_session, &LessonSession::stateChanged, this, &LessonPanel::showState);
    connect(&m_session, &LessonSession::closed, this, &LessonPanel::showStep);
    connect(&m_session, &LessonSession::predictionChanged, this, [this] {
        if (const std::optional<int> chosen = m_session.prediction(m_session.stepIndex()))
            if (QAbstractButton* button = m_choices->button(*chosen))
                button->setChecked(true);
    });
    showStep();
}

void LessonPanel::showStep()
{
    // The choices of this step's question, none checked unless the student chose before.
    for (QAbstractButton* button : m_choices->buttons()) {
        m_choices->removeButton(button);
        delete button;
    }
    for (const auto& [index, label] : m_verdicts)
        delete label;
    m_verdicts.clear();
    m_start->setVisible(!m_session.isOpen());
    m_studentBox->setVisible(m_session.isOpen());
    m_ownLabel->setVisible(m_session.isOpen());
    m_ownExplanation->setVisible(m_session.isOpen());
    m_run->setVisible(m_session.isOpen());
    if (!m_session.isOpen()) {
        m_lessonTitle->setText(tr("Guided lessons"));
        m_heading->setText(tr("No lesson open: Help > Lessons opens one."));
        m_text->setText(
            tr("A lesson sets the simulation up step by step, asks what you expect, runs, puts the cursor on "
               "the instant to look at, and explains what the simulation measured. Start with "
               "\"01-stick-slip\"."));
        m_predictBox->hide();
        m_run->setEnabled(false);
        m_status->clear();
        m_results->hide();
        for (QPushButton* b : {m_back, m_next, m_restart, m_explore})
            b->setEnabled(false);
        return;
    }
    const hs::LessonStep& step = m_session.step();
    const std::size_t i = m_session.stepIndex();
    m_lessonTitle->setText(qs(m_session.lesson().title));
    m_heading->setText(tr("Step %1 of %2: %3").arg(i + 1).arg(m_session.stepCount()).arg(qs(step.title)));
    m_text->setText(qs(step.text));
    m_predictBox->setVisible(step.predict.has_value());
    if (step.predict) {
        m_question->setText(qs(step.predict->question));
        const std::optional<int> chosen = m_session.prediction(i);
        // In the lesson's fixed shuffled order; a button's id is the choice's index in the file.
        for (const std::size_t c : hs::choiceOrder(m_session.lesson(), i)) {
            auto* button = new QRadioButton(qs(step.predict->choices[c].text), m_predictBox);
            button->setChecked(chosen && *chosen == static_cast<int>(c));
            m_choices->addButton(button, static_cast<int>(c));
            m_choiceColumn->addWidget(button);
            auto* verdict = wrappedLabel(m_predictBox);
            verdict->setContentsMargins(22, 0, 0, 4);
            verdict->hide();
            m_choiceColumn->addWidget(verdict);
            m_verdicts.emplace_back(static_cast<int>(c), verdict);
        }
    }
    {
        const QSignalBlocker block(m_ownExplanation);
        m_ownExplanation->setPlainText(m_session.explanation(i));
    }
    m_name->setText(m_session.studentName());
    m_date->setText(m_session.studentDate());
    m_back->setEnabled(i > 0);
    m_next->setEnabled(i + 1 < m_session.stepCount());
    m_restart->setEnabled(true);
    m_explore->setEnabled(true);
    showState();
}

void LessonPanel::showState()
{
    if (!m_session.isOpen())
        return;
    const std::size_t i = m_session.stepIndex();
    const hs::LessonStep& step = m_session.step();
    const LessonSession::State state = m_session.state();
    const bool running = state == LessonSession::State::Running;
    const hs::StepVerification* verification =
        state == LessonSession::State::Done ? m_session.verification(i) : nullptr;
    m_run->setEnabled(!running);
    m_run->setText(m_session.hasRun(i) ? tr("Run this step again") : tr("Run this step"));
    // Once the step has run the answer is out: the choice is kept as it was.
    for (QAbstractButton* button : m_choices->buttons())
        button->setEnabled(!running && !m_session.hasRun(i));
    switch (state) {
    case LessonSession::State::NotRun:
        m_status->setText(step.predict ? tr("Choose your prediction, then run the step.") : tr("Run the step."));
        break;
    case LessonSession::State::Running: m_status->setText(tr("Running the step at full speed...")); break;
    case LessonSession::State::Done: m_status->setText(m_session.failure()); break;
    case LessonSession::State::Failed:
        m_status->setText(tr("The step could not run: %1").arg(m_session.failure()));
        break;
    }

    m_results->setVisible(verification != nullptr);
    m_checkLines.clear();
    // What the lesson says of every choice, once the step has run; the student's own in bold.
    for (const auto& [index, label] : m_verdicts) {
        label->setVisible(verification != nullptr && step.predict);
        if (!verification || !step.predict)
            continue;
        const bool right = index == step.predict->answer;
        const bool mine = m_session.prediction(i) == index;
        const QString text = choiceVerdict(*step.predict, static_cast<std::size_t>(index)).toHtmlEscaped();
        label->setText(QStringLiteral("<span style=\"color:%1\">%2</span> %3%4")
                           .arg(right ? QStringLiteral("#1a7f37") : QStringLiteral("#c62828"),
                                right ? QStringLiteral("&#10004;") : QStringLiteral("&#10008;"),
                                mine ? QStringLiteral("<b>%1</b> ").arg(tr("Your choice.")) : QString(), text));
    }
    if (!verification) {
        m_answer->clear();
        m_explain->clear();
        m_checks->clear();
        m_seek->clear();
        return;
    }
    m_answer->setText(step.predict
                          ? predictionLine(*step.predict, m_session.prediction(i), verification->seekTime.has_value())
                          : QString());
    m_answer->setVisible(step.predict.has_value());
    m_explain->setText(qs(step.explain));
    m_explain->setVisible(!step.explain.empty());
    QString html;
    for (const hs::CheckOutcome& outcome : verification->checks) {
        m_checkLines << checkLine(outcome);
        html += QStringLiteral("<p style=\"margin:2px 0\"><span style=\"color:%1\">%2</span> %3</p>")
                    .arg(outcome.held ? QStringLiteral("#1a7f37") : QStringLiteral("#c62828"),
                         outcome.held ? QStringLiteral("&#10004;") : QStringLiteral("&#10008;"),
                         m_checkLines.back().toHtmlEscaped());
    }
    m_checks->setText(html.isEmpty() ? QString() : tr("<b>What the simulation measured</b>") + html);
    m_checks->setVisible(!html.isEmpty());
    m_seek->setText(seekLine(step, *verification));
    m_seek->setVisible(!m_seek->text().isEmpty());
    // The results in sight once laid out (they are at the bottom of the step).
    QTimer::singleShot(0, this, [this] { m_scroll->ensureWidgetVisible(m_results, 0, 0); });
}

QString LessonPanel::headingText() const
{
    return m_heading->text();
}

QString LessonPanel::stepText() const
{
    return m_text->text();
}

QString LessonPanel::statusText() const
{
    return m_status->text();
}

bool LessonPanel::resultsVisible() const
{
    return !m_results->isHidden();
}

QString LessonPanel::answerText() const
{
    return m_answer->text();
}

QString LessonPanel::explanationText() const
{
    return m_explain->text();
}

QStringList LessonPanel::checkTexts() const
{
    return m_checkLines;
}

std::vector<int> LessonPanel::shownChoices() const
{
    std::vector<int> out;
    for (const auto& [index, label] : m_verdicts)
        out.push_back(index);
    return out;
}

QStringList LessonPanel::verdictTexts() const
{
    QStringList out;
    for (const auto& [index, label] : m_verdicts)
        if (!label->isHidden())
            out << label->text();
    return out;
}

QString LessonPanel::seekText() const
{
    return m_seek->text();
}

} // namespace hsui
