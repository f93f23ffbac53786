<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de">
<context>
    <name>xtas::AnnotationEditor</name>
    <message>
        <source>Relabel segment %1 as %2</source>
        <translation>Segment %1 als %2 neu beschriften</translation>
    </message>
    <message>
        <source>Move boundary to frame %1</source>
        <translation>Grenze auf Frame %1 verschieben</translation>
    </message>
    <message>
        <source>Split at frame %1</source>
        <translation>Bei Frame %1 teilen</translation>
    </message>
    <message>
        <source>Merge segment %1 with the next</source>
        <translation>Segment %1 mit dem nächsten zusammenführen</translation>
    </message>
    <message>
        <source>Merge segment %1 with the previous</source>
        <translation>Segment %1 mit dem vorherigen zusammenführen</translation>
    </message>
    <message>
        <source>Delete segment %1</source>
        <translation>Segment %1 löschen</translation>
    </message>
    <message>
        <source>%1: the segments do not tile the stream: %2</source>
        <translation>%1: Die Segmente decken den Stream nicht lückenlos ab: %2</translation>
    </message>
    <message>
        <source>%1 is for stream %2 with %3 frames, not %4 with %5 frames</source>
        <translation>%1 gehört zu Stream %2 mit %3 Frames, nicht zu %4 mit %5 Frames</translation>
    </message>
    <message>
        <source>%1: %2 frames, but stream %3 has %4</source>
        <translation>%1: %2 Frames, Stream %3 hat aber %4</translation>
    </message>
    <message>
        <source>Import %1</source>
        <translation>%1 importieren</translation>
    </message>
    <message>
        <source>%1: there is no class %2 (the vocabulary has %3)</source>
        <translation>%1: Es gibt keine Klasse %2 (das Vokabular hat %3)</translation>
    </message>
    <message>
        <source>Mark %1 in progress</source>
        <translation>%1 als in Bearbeitung markieren</translation>
    </message>
    <message>
        <source>Mark %1 done</source>
        <translation>%1 als fertig markieren</translation>
    </message>
    <message>
        <source>Approve %1</source>
        <translation>%1 freigeben</translation>
    </message>
</context>
<context>
    <name>xtas::AnnotationWorkspace</name>
    <message>
        <source>%1: no stream named %2</source>
        <translation>%1: kein Stream namens %2</translation>
    </message>
    <message>
        <source>%1: stream %2 has neither labels nor a declared frame count to annotate</source>
        <translation>%1: Stream %2 hat weder Labels noch eine angegebene Frame-Anzahl zum Annotieren</translation>
    </message>
    <message>
        <source>%1: %2 frames, but the dataset declares %3 for stream %4</source>
        <translation>%1: %2 Frames, der Datensatz gibt für Stream %4 aber %3 an</translation>
    </message>
    <message>
        <source>%1: stream %2 has no label file</source>
        <translation>%1: Stream %2 hat keine Label-Datei</translation>
    </message>
    <message>
        <source>%1: no frames to start from</source>
        <translation>%1: keine Frames, mit denen begonnen werden kann</translation>
    </message>
    <message>
        <source>%1: the annotation of %2 is open already</source>
        <translation>%1: die Annotation von %2 ist bereits geöffnet</translation>
    </message>
</context>
<context>
    <name>xtas::DatasetTreeModel</name>
    <message>
        <source>Name</source>
        <translation>Name</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>Frames</translation>
    </message>
    <message>
        <source>Annotation</source>
        <translation>Annotation</translation>
    </message>
    <message>
        <source>not annotated</source>
        <translation>nicht annotiert</translation>
    </message>
    <message>
        <source>ground truth</source>
        <translation>Ground Truth</translation>
    </message>
    <message>
        <source>draft</source>
        <translation>Entwurf</translation>
    </message>
    <message>
        <source>(no split)</source>
        <translation>(keine Teilmenge)</translation>
    </message>
    <message>
        <source>Hand demonstrations</source>
        <translation>Hand-Demonstrationen</translation>
    </message>
    <message>
        <source>Robot demonstrations</source>
        <translation>Roboter-Demonstrationen</translation>
    </message>
    <message>
        <source>%1 of %2 views annotated</source>
        <translation>%1/%2 Ansichten annotiert</translation>
    </message>
    <message>
        <source>%1, modified</source>
        <translation>%1, geändert</translation>
    </message>
    <message>
        <source>done</source>
        <translation>fertig</translation>
    </message>
    <message>
        <source>approved</source>
        <translation>freigegeben</translation>
    </message>
</context>
<context>
    <name>xtas::FineTuneDialog</name>
    <message>
        <source>Fine-tune a Model</source>
        <translation>Modell feinabstimmen</translation>
    </message>
    <message>
        <source>(none: train from scratch)</source>
        <translation>(keins: von Grund auf trainieren)</translation>
    </message>
    <message>
        <source>Browse...</source>
        <translation>Durchsuchen...</translation>
    </message>
    <message>
        <source>Source Model Bundle</source>
        <translation>Quell-Modellpaket</translation>
    </message>
    <message>
        <source>robot</source>
        <translation>Roboter</translation>
    </message>
    <message>
        <source>hand</source>
        <translation>Hand</translation>
    </message>
    <message>
        <source>(no validation)</source>
        <translation>(keine Validierung)</translation>
    </message>
    <message>
        <source>Source bundle</source>
        <translation>Quellpaket</translation>
    </message>
    <message>
        <source>Domain</source>
        <translation>Domäne</translation>
    </message>
    <message>
        <source>Training split</source>
        <translation>Trainings-Teilmenge</translation>
    </message>
    <message>
        <source>Validation split</source>
        <translation>Validierungs-Teilmenge</translation>
    </message>
    <message>
        <source>Epochs</source>
        <translation>Epochen</translation>
    </message>
    <message>
        <source>Seed</source>
        <translation>Seed</translation>
    </message>
    <message>
        <source>Output bundle</source>
        <translation>Ausgabepaket</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>Starten</translation>
    </message>
    <message>
        <source>Cannot start</source>
        <translation>Start nicht möglich</translation>
    </message>
    <message>
        <source>The run is `xtas train` in the background; its curves and log are in the Jobs panel.</source>
        <translation>Der Lauf ist `xtas train` im Hintergrund; Kurven und Protokoll stehen im Bereich Aufträge.</translation>
    </message>
    <message>
        <source>The dataset has no %1 split to train on.</source>
        <translation>Der Datensatz hat keine Teilmenge %1 zum Trainieren.</translation>
    </message>
    <message>
        <source>%1 is not a model bundle (no model.json).</source>
        <translation>%1 ist kein Modellpaket (keine model.json).</translation>
    </message>
    <message>
        <source>Choose an output folder.</source>
        <translation>Wählen Sie einen Ausgabeordner.</translation>
    </message>
    <message>
        <source>%1 already holds a model; choose another output folder.</source>
        <translation>%1 enthält bereits ein Modell; wählen Sie einen anderen Ausgabeordner.</translation>
    </message>
    <message>
        <source>(do not calibrate)</source>
        <translation>(nicht kalibrieren)</translation>
    </message>
    <message>
        <source>Calibrate on</source>
        <translation>Kalibrieren auf</translation>
    </message>
    <message>
        <source>The validation split is the training split; choose another one (or none).</source>
        <translation>Die Validierungs-Teilmenge ist die Trainings-Teilmenge; wählen Sie eine andere (oder keine).</translation>
    </message>
    <message>
        <source>Calibrating on the training split would make the prediction sets too small; choose another split.</source>
        <translation>Eine Kalibrierung auf der Trainings-Teilmenge machte die Vorhersagemengen zu klein; wählen Sie eine andere Teilmenge.</translation>
    </message>
    <message>
        <source>torch (default)</source>
        <translation>torch (Standard)</translation>
    </message>
    <message>
        <source>as the source bundle</source>
        <translation>wie das Quellpaket</translation>
    </message>
    <message>
        <source>torch</source>
        <translation>torch</translation>
    </message>
    <message>
        <source>fast (cheaper on CPU)</source>
        <translation>fast (günstiger auf der CPU)</translation>
    </message>
    <message>
        <source>How training draws its dropout masks: torch&apos;s, or fast 16-bit draws that make training on a CPU faster (README, Benchmarks)</source>
        <translation>Wie das Training seine Dropout-Masken zieht: die von torch oder schnelle 16-Bit-Ziehungen, die das Training auf einer CPU beschleunigen (README, Benchmarks)</translation>
    </message>
    <message>
        <source>Dropout masks</source>
        <translation>Dropout-Masken</translation>
    </message>
</context>
<context>
    <name>xtas::InspectorPanel</name>
    <message>
        <source>Inspector</source>
        <translation>Inspektor</translation>
    </message>
    <message>
        <source>Ground-truth segments</source>
        <translation>Ground-Truth-Segmente</translation>
    </message>
</context>
<context>
    <name>xtas::Job</name>
    <message>
        <source>queued</source>
        <translation>wartend</translation>
    </message>
    <message>
        <source>running</source>
        <translation>läuft</translation>
    </message>
    <message>
        <source>done</source>
        <translation>fertig</translation>
    </message>
    <message>
        <source>failed</source>
        <translation>fehlgeschlagen</translation>
    </message>
    <message>
        <source>cancelled</source>
        <translation>abgebrochen</translation>
    </message>
    <message>
        <source>starting</source>
        <translation>startet</translation>
    </message>
</context>
<context>
    <name>xtas::JobsPanel</name>
    <message>
        <source>Cancel Job</source>
        <translation>Auftrag abbrechen</translation>
    </message>
    <message>
        <source>Clear Finished</source>
        <translation>Erledigte entfernen</translation>
    </message>
    <message>
        <source>Jobs</source>
        <translation>Aufträge</translation>
    </message>
    <message>
        <source>Job log</source>
        <translation>Auftragsprotokoll</translation>
    </message>
</context>
<context>
    <name>xtas::LabelPalette</name>
    <message>
        <source>Relabel Segment</source>
        <translation>Segment neu beschriften</translation>
    </message>
    <message>
        <source>Type to search labels (name or number)</source>
        <translation>Label suchen (Name oder Nummer)</translation>
    </message>
    <message>
        <source>    (unlabelled)</source>
        <translation>    (unbeschriftet)</translation>
    </message>
    <message>
        <source>unlabelled none clear</source>
        <translation>unbeschriftet keins leeren unlabelled none clear</translation>
    </message>
</context>
<context>
    <name>xtas::MainWindow</name>
    <message>
        <source>XTAS Workbench</source>
        <translation>XTAS Workbench</translation>
    </message>
    <message>
        <source>Dataset browser</source>
        <translation>Datensatz-Browser</translation>
    </message>
    <message>
        <source>Stream details</source>
        <translation>Stream-Details</translation>
    </message>
    <message>
        <source>Position</source>
        <translation>Position</translation>
    </message>
    <message>
        <source>Playback speed ([ slower, ] faster)</source>
        <translation>Wiedergabegeschwindigkeit ([ langsamer, ] schneller)</translation>
    </message>
    <message>
        <source>Inspector</source>
        <translation>Inspektor</translation>
    </message>
    <message>
        <source>Review</source>
        <translation>Prüfung</translation>
    </message>
    <message>
        <source>Play</source>
        <translation>Abspielen</translation>
    </message>
    <message>
        <source>|&lt; Segment</source>
        <translation>|&lt; Segment</translation>
    </message>
    <message>
        <source>&lt; Frame</source>
        <translation>&lt; Frame</translation>
    </message>
    <message>
        <source>Frame &gt;</source>
        <translation>Frame &gt;</translation>
    </message>
    <message>
        <source>Segment &gt;|</source>
        <translation>Segment &gt;|</translation>
    </message>
    <message>
        <source>Loop</source>
        <translation>Schleife</translation>
    </message>
    <message>
        <source>Pause</source>
        <translation>Pause</translation>
    </message>
    <message>
        <source>Cannot open the dataset</source>
        <translation>Datensatz kann nicht geöffnet werden</translation>
    </message>
    <message>
        <source>Open another dataset</source>
        <translation>Anderen Datensatz öffnen</translation>
    </message>
    <message>
        <source>%1[*] - XTAS Workbench</source>
        <translation>%1[*] - XTAS Workbench</translation>
    </message>
    <message>
        <source>%1 demonstrations, %2 streams, %3 classes</source>
        <translation>%1 Demonstrationen, %2 Streams, %3 Klassen</translation>
    </message>
    <message>
        <source>Select a stream in the dataset browser.</source>
        <translation>Wählen Sie einen Stream im Datensatz-Browser.</translation>
    </message>
    <message>
        <source>Predictions for %1 streams loaded from %2</source>
        <translation>Vorhersagen für %1 Streams aus %2 geladen</translation>
    </message>
    <message>
        <source>Some predictions were not loaded</source>
        <translation>Einige Vorhersagen wurden nicht geladen</translation>
    </message>
    <message>
        <source>Cannot load the VLM suggestions</source>
        <translation>VLM-Vorschläge können nicht geladen werden</translation>
    </message>
    <message>
        <source>(none)</source>
        <translation>(keine)</translation>
    </message>
    <message>
        <source>Demonstration</source>
        <translation>Demonstration</translation>
    </message>
    <message>
        <source>hand</source>
        <translation>Hand</translation>
    </message>
    <message>
        <source>robot</source>
        <translation>Roboter</translation>
    </message>
    <message>
        <source>View</source>
        <translation>Ansicht</translation>
    </message>
    <message>
        <source>single</source>
        <translation>einzeln</translation>
    </message>
    <message>
        <source>Splits</source>
        <translation>Teilmengen</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>Frames</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>unbekannt</translation>
    </message>
    <message>
        <source>Frame rate</source>
        <translation>Framerate</translation>
    </message>
    <message>
        <source>Frame offset</source>
        <translation>Frame-Versatz</translation>
    </message>
    <message>
        <source>Video</source>
        <translation>Video</translation>
    </message>
    <message>
        <source>Features</source>
        <translation>Merkmale</translation>
    </message>
    <message>
        <source>Labels</source>
        <translation>Labels</translation>
    </message>
    <message>
        <source>Annotation</source>
        <translation>Annotation</translation>
    </message>
    <message>
        <source>Ground truth</source>
        <translation>Ground Truth</translation>
    </message>
    <message>
        <source>Ground truth (%1)</source>
        <translation>Ground Truth (%1)</translation>
    </message>
    <message>
        <source>Prediction (%1)</source>
        <translation>Vorhersage (%1)</translation>
    </message>
    <message>
        <source>Confidence</source>
        <translation>Konfidenz</translation>
    </message>
    <message>
        <source>Set size</source>
        <translation>Mengengröße</translation>
    </message>
    <message>
        <source>&lt;b&gt;Set size %1&lt;/b&gt; at frame %2&lt;br&gt;%3</source>
        <translation>&lt;b&gt;Mengengröße %1&lt;/b&gt; bei Frame %2&lt;br&gt;%3</translation>
    </message>
    <message>
        <source>Flagged</source>
        <translation>Markiert</translation>
    </message>
    <message>
        <source>confidence %1</source>
        <translation>Konfidenz %1</translation>
    </message>
    <message>
        <source>short</source>
        <translation>kurz</translation>
    </message>
    <message>
        <source>VLM suggestions</source>
        <translation>VLM-Vorschläge</translation>
    </message>
    <message>
        <source>%1%2</source>
        <translation>%1%2</translation>
    </message>
    <message>
        <source> (accepted)</source>
        <translation> (übernommen)</translation>
    </message>
    <message>
        <source>no answer: %1</source>
        <translation>keine Antwort: %1</translation>
    </message>
    <message>
        <source>frame %1 / %2   %3   %4</source>
        <translation>Frame %1 / %2   %3   %4</translation>
    </message>
    <message>
        <source>&lt;b&gt;Frame %1&lt;/b&gt; (%2)</source>
        <translation>&lt;b&gt;Frame %1&lt;/b&gt; (%2)</translation>
    </message>
    <message>
        <source> by %1</source>
        <translation> von %1</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Prediction (%1)&lt;/b&gt;: %2</source>
        <translation>&lt;p&gt;&lt;b&gt;Vorhersage (%1)&lt;/b&gt;: %2</translation>
    </message>
    <message>
        <source>, confidence %1</source>
        <translation>, Konfidenz %1</translation>
    </message>
    <message>
        <source>&lt;br&gt;prediction set (%1):</source>
        <translation>&lt;br&gt;Vorhersagemenge (%1):</translation>
    </message>
    <message>
        <source>Quit</source>
        <translation>Beenden</translation>
    </message>
    <message>
        <source>&amp;File</source>
        <translation>&amp;Datei</translation>
    </message>
    <message>
        <source>&amp;Open Dataset...</source>
        <translation>Datensatz ö&amp;ffnen...</translation>
    </message>
    <message>
        <source>Open &amp;Sample</source>
        <translation>Beis&amp;piel öffnen</translation>
    </message>
    <message>
        <source>Load &amp;Predictions...</source>
        <translation>&amp;Vorhersagen laden...</translation>
    </message>
    <message>
        <source>Prediction Folder (xtas predict --out)</source>
        <translation>Vorhersageordner (xtas predict --out)</translation>
    </message>
    <message>
        <source>Load &amp;VLM Suggestions...</source>
        <translation>VLM-Vorschläge &amp;laden...</translation>
    </message>
    <message>
        <source>VLM Suggestions (xtas vlm --out)</source>
        <translation>VLM-Vorschläge (xtas vlm --out)</translation>
    </message>
    <message>
        <source>suggestions.json (*.json)</source>
        <translation>suggestions.json (*.json)</translation>
    </message>
    <message>
        <source>&amp;Save Annotation</source>
        <translation>Annotation &amp;speichern</translation>
    </message>
    <message>
        <source>Save &amp;All Annotations</source>
        <translation>&amp;Alle Annotationen speichern</translation>
    </message>
    <message>
        <source>&amp;Import Ground Truth...</source>
        <translation>Ground Truth &amp;importieren...</translation>
    </message>
    <message>
        <source>&amp;Export Ground Truth...</source>
        <translation>Ground Truth &amp;exportieren...</translation>
    </message>
    <message>
        <source>&amp;Quit</source>
        <translation>&amp;Beenden</translation>
    </message>
    <message>
        <source>&amp;Edit</source>
        <translation>&amp;Bearbeiten</translation>
    </message>
    <message>
        <source>&amp;Undo</source>
        <translation>&amp;Rückgängig</translation>
    </message>
    <message>
        <source>&amp;Redo</source>
        <translation>&amp;Wiederholen</translation>
    </message>
    <message>
        <source>Re&amp;label Segment...</source>
        <translation>Segment &amp;neu beschriften...</translation>
    </message>
    <message>
        <source>&amp;Split at Playhead</source>
        <translation>An Abspielposition &amp;teilen</translation>
    </message>
    <message>
        <source>&amp;Merge with Next</source>
        <translation>Mit nächstem &amp;zusammenführen</translation>
    </message>
    <message>
        <source>Merge with &amp;Previous</source>
        <translation>Mit &amp;vorherigem zusammenführen</translation>
    </message>
    <message>
        <source>&amp;Delete Segment</source>
        <translation>Segment &amp;löschen</translation>
    </message>
    <message>
        <source>Label %1</source>
        <translation>Label %1</translation>
    </message>
    <message>
        <source>&amp;Playback</source>
        <translation>&amp;Wiedergabe</translation>
    </message>
    <message>
        <source>&amp;Loop Segment</source>
        <translation>Segment in &amp;Schleife</translation>
    </message>
    <message>
        <source>Next Frame</source>
        <translation>Nächster Frame</translation>
    </message>
    <message>
        <source>Previous Frame</source>
        <translation>Vorheriger Frame</translation>
    </message>
    <message>
        <source>10 Frames Forward</source>
        <translation>10 Frames vor</translation>
    </message>
    <message>
        <source>10 Frames Back</source>
        <translation>10 Frames zurück</translation>
    </message>
    <message>
        <source>Segment Start</source>
        <translation>Segmentanfang</translation>
    </message>
    <message>
        <source>Segment End</source>
        <translation>Segmentende</translation>
    </message>
    <message>
        <source>Next Segment</source>
        <translation>Nächstes Segment</translation>
    </message>
    <message>
        <source>Previous Segment</source>
        <translation>Vorheriges Segment</translation>
    </message>
    <message>
        <source>Faster</source>
        <translation>Schneller</translation>
    </message>
    <message>
        <source>Slower</source>
        <translation>Langsamer</translation>
    </message>
    <message>
        <source>&amp;View</source>
        <translation>&amp;Ansicht</translation>
    </message>
    <message>
        <source>Zoom &amp;In</source>
        <translation>Ver&amp;größern</translation>
    </message>
    <message>
        <source>Zoom &amp;Out</source>
        <translation>Ver&amp;kleinern</translation>
    </message>
    <message>
        <source>&amp;Fit Timeline</source>
        <translation>Zeitleiste &amp;einpassen</translation>
    </message>
    <message>
        <source>&amp;Help</source>
        <translation>&amp;Hilfe</translation>
    </message>
    <message>
        <source>&amp;Keyboard Shortcuts</source>
        <translation>&amp;Tastenkürzel</translation>
    </message>
    <message>
        <source>&lt;tr&gt;&lt;td&gt;0-9&lt;/td&gt;&lt;td&gt;Relabel the segment by class number (two digits typed quickly: 10-21)&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</source>
        <translation>&lt;tr&gt;&lt;td&gt;0-9&lt;/td&gt;&lt;td&gt;Segment per Klassennummer neu beschriften (zwei Ziffern schnell getippt: 10-21)&lt;/td&gt;&lt;/tr&gt;&lt;/table&gt;</translation>
    </message>
    <message>
        <source>Keyboard Shortcuts</source>
        <translation>Tastenkürzel</translation>
    </message>
    <message>
        <source>&amp;About XTAS Workbench</source>
        <translation>Ü&amp;ber XTAS Workbench</translation>
    </message>
    <message>
        <source>About XTAS Workbench</source>
        <translation>Über XTAS Workbench</translation>
    </message>
    <message>
        <source>XTAS Workbench %1
Uncertainty-aware action segmentation of assembly demonstrations.</source>
        <translation>XTAS Workbench %1
Unsicherheitsbewusste Aktionssegmentierung von Montage-Demonstrationen.</translation>
    </message>
    <message>
        <source>Open Dataset Folder</source>
        <translation>Datensatzordner öffnen</translation>
    </message>
    <message>
        <source>There is no class %1 (the vocabulary has %2)</source>
        <translation>Es gibt keine Klasse %1 (das Vokabular hat %2)</translation>
    </message>
    <message>
        <source>Playback speed %1x</source>
        <translation>Wiedergabegeschwindigkeit %1x</translation>
    </message>
    <message>
        <source>Not saved</source>
        <translation>Nicht gespeichert</translation>
    </message>
    <message>
        <source>Saved %1</source>
        <translation>%1 gespeichert</translation>
    </message>
    <message>
        <source>Some annotations were not saved</source>
        <translation>Einige Annotationen wurden nicht gespeichert</translation>
    </message>
    <message numerus="yes">
        <source>Saved %n annotation(s)</source>
        <translation>
            <numerusform>%n Annotation gespeichert</numerusform>
            <numerusform>%n Annotationen gespeichert</numerusform>
        </translation>
    </message>
    <message>
        <source>Export Ground Truth</source>
        <translation>Ground Truth exportieren</translation>
    </message>
    <message>
        <source>Label files (*.txt)</source>
        <translation>Label-Dateien (*.txt)</translation>
    </message>
    <message>
        <source>Not exported</source>
        <translation>Nicht exportiert</translation>
    </message>
    <message>
        <source>Exported %1</source>
        <translation>%1 exportiert</translation>
    </message>
    <message>
        <source>Import Ground Truth</source>
        <translation>Ground Truth importieren</translation>
    </message>
    <message>
        <source>Unsaved annotation changes in: %1.
Save them?</source>
        <translation>Ungespeicherte Annotationsänderungen in: %1.
Jetzt speichern?</translation>
    </message>
    <message>
        <source>Recover unsaved changes</source>
        <translation>Ungespeicherte Änderungen wiederherstellen</translation>
    </message>
    <message>
        <source>Recover autosaved changes</source>
        <translation>Automatisch gesicherte Änderungen wiederherstellen</translation>
    </message>
    <message>
        <source>Autosave failed: %1</source>
        <translation>Automatische Sicherung fehlgeschlagen: %1</translation>
    </message>
    <message>
        <source>Jobs</source>
        <translation>Aufträge</translation>
    </message>
    <message>
        <source>Jobs (%1)</source>
        <translation>Aufträge (%1)</translation>
    </message>
    <message>
        <source>&amp;Model</source>
        <translation>&amp;Modell</translation>
    </message>
    <message>
        <source>&amp;Choose Model Bundle...</source>
        <translation>Modellpaket &amp;wählen...</translation>
    </message>
    <message>
        <source>Model Bundle (model.json + model.pt)</source>
        <translation>Modellpaket (model.json + model.pt)</translation>
    </message>
    <message>
        <source>Run Inference on &amp;Stream</source>
        <translation>Inferenz für &amp;Stream ausführen</translation>
    </message>
    <message>
        <source>Run Inference on &amp;Demonstration</source>
        <translation>Inferenz für &amp;Demonstration ausführen</translation>
    </message>
    <message>
        <source>Run Inference on S&amp;plit</source>
        <translation>Inferenz für &amp;Teilmenge ausführen</translation>
    </message>
    <message>
        <source>&amp;Fine-tune...</source>
        <translation>&amp;Feinabstimmen...</translation>
    </message>
    <message>
        <source>&amp;Extract Features...</source>
        <translation>&amp;Merkmale extrahieren...</translation>
    </message>
    <message>
        <source>Show &amp;Jobs</source>
        <translation>&amp;Aufträge anzeigen</translation>
    </message>
    <message>
        <source>&amp;Settings...</source>
        <translation>&amp;Einstellungen...</translation>
    </message>
    <message>
        <source>%1 failed: %2</source>
        <translation>%1 fehlgeschlagen: %2</translation>
    </message>
    <message>
        <source>%1: %2</source>
        <translation>%1: %2</translation>
    </message>
    <message>
        <source>The language changes when the workbench is started again.</source>
        <translation>Die Sprache ändert sich beim nächsten Start der Workbench.</translation>
    </message>
    <message>
        <source>Model: %1</source>
        <translation>Modell: %1</translation>
    </message>
    <message>
        <source>%1 (%2 of %3)</source>
        <translation>%1 (%2 von %3)</translation>
    </message>
    <message>
        <source>Choose a model bundle first (Model &gt; Choose Model Bundle)</source>
        <translation>Wählen Sie zuerst ein Modellpaket (Modell &gt; Modellpaket wählen)</translation>
    </message>
    <message>
        <source>Inference on %1</source>
        <translation>Inferenz für %1</translation>
    </message>
    <message numerus="yes">
        <source>Inference on %n streams</source>
        <translation>
            <numerusform>Inferenz für %n Stream</numerusform>
            <numerusform>Inferenz für %n Streams</numerusform>
        </translation>
    </message>
    <message>
        <source>%1: done (%2)</source>
        <translation>%1: fertig (%2)</translation>
    </message>
    <message>
        <source>Fine-tune %1</source>
        <translation>%1 feinabstimmen</translation>
    </message>
    <message>
        <source>Fine-tuning finished</source>
        <translation>Feinabstimmung abgeschlossen</translation>
    </message>
    <message>
        <source>X3D-M Backbone (TorchScript, see README: tools/export_x3d.py)</source>
        <translation>X3D-M-Backbone (TorchScript, siehe README: tools/export_x3d.py)</translation>
    </message>
    <message>
        <source>TorchScript (*.pt)</source>
        <translation>TorchScript (*.pt)</translation>
    </message>
    <message>
        <source>Extract features</source>
        <translation>Merkmale extrahieren</translation>
    </message>
    <message>
        <source>Jobs are running</source>
        <translation>Aufträge laufen noch</translation>
    </message>
    <message>
        <source>%1 still running or queued:
%2

Cancel them and quit? (A cancelled training run keeps its last epoch.)</source>
        <translation>Noch laufend oder wartend: %1
%2

Abbrechen und beenden? (Ein abgebrochenes Training behält seine letzte Epoche.)</translation>
    </message>
    <message>
        <source>No pending VLM suggestions in the queue.</source>
        <translation>Keine offenen VLM-Vorschläge in der Prüfliste.</translation>
    </message>
    <message>
        <source>Accept All</source>
        <translation>Alle übernehmen</translation>
    </message>
    <message>
        <source>The %1 rule keeps %2 of %3 pending suggestions.
%4

Write them into the ground truth?</source>
        <translation>Die Regel %1 behält %2 von %3 offenen Vorschlägen.
%4

In die Ground Truth übernehmen?</translation>
    </message>
    <message>
        <source>edit-safe</source>
        <translation>edit-safe</translation>
    </message>
    <message>
        <source>set-safe</source>
        <translation>set-safe</translation>
    </message>
    <message>
        <source>none</source>
        <translation>keine</translation>
    </message>
    <message>
        <source>Set the VLM endpoint first (Model &gt; Settings).</source>
        <translation>Legen Sie zuerst den VLM-Endpunkt fest (Modell &gt; Einstellungen).</translation>
    </message>
    <message>
        <source>Ask the VLM about %1</source>
        <translation>VLM zu %1 befragen</translation>
    </message>
    <message>
        <source>asking %1</source>
        <translation>Anfrage an %1</translation>
    </message>
    <message numerus="yes">
        <source>The VLM answered %n question(s) about %1</source>
        <translation>
            <numerusform>Das VLM hat %n Frage zu %1 beantwortet</numerusform>
            <numerusform>Das VLM hat %n Fragen zu %1 beantwortet</numerusform>
        </translation>
    </message>
    <message>
        <source>Live</source>
        <translation>Live</translation>
    </message>
    <message>
        <source>Mistakes</source>
        <translation>Fehler</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt; (score %2, raised at frame %3)&lt;br&gt;%4</source>
        <translation>&lt;b&gt;%1&lt;/b&gt; (Wert %2, gemeldet bei Frame %3)&lt;br&gt;%4</translation>
    </message>
    <message>
        <source>&amp;Learn Task Model</source>
        <translation>Aufgabenmodell &amp;lernen</translation>
    </message>
    <message>
        <source>Cannot learn the task model</source>
        <translation>Das Aufgabenmodell kann nicht gelernt werden</translation>
    </message>
    <message>
        <source>Choose &amp;Task Model...</source>
        <translation>&amp;Aufgabenmodell wählen...</translation>
    </message>
    <message>
        <source>Task Model</source>
        <translation>Aufgabenmodell</translation>
    </message>
    <message>
        <source>Task models (*.json)</source>
        <translation>Aufgabenmodelle (*.json)</translation>
    </message>
    <message>
        <source>Load &amp;Mistakes...</source>
        <translation>&amp;Fehler laden...</translation>
    </message>
    <message>
        <source>Mistakes folder (xtas mistakes --out)</source>
        <translation>Fehlerordner (xtas mistakes --out)</translation>
    </message>
    <message>
        <source>&amp;Live</source>
        <translation>&amp;Live</translation>
    </message>
    <message>
        <source>Live: the causal model&apos;s view up to the playhead, with the next action and alerts (Ctrl+L)</source>
        <translation>Live: die Sicht des kausalen Modells bis zur Abspielposition, mit der nächsten Aktion und Warnungen (Strg+L)</translation>
    </message>
    <message>
        <source>Now / Next</source>
        <translation>Jetzt / Als Nächstes</translation>
    </message>
    <message>
        <source>Cannot use the task model</source>
        <translation>Das Aufgabenmodell kann nicht verwendet werden</translation>
    </message>
    <message>
        <source>Task model %1: %2 steps from %3 correct demonstrations</source>
        <translation>Aufgabenmodell %1: %2 Schritte aus %3 korrekten Demonstrationen</translation>
    </message>
    <message>
        <source>Learn Task Model</source>
        <translation>Aufgabenmodell lernen</translation>
    </message>
    <message>
        <source>Replace %1?</source>
        <translation>%1 ersetzen?</translation>
    </message>
    <message>
        <source>%1: no &lt;stream&gt;.mistakes.json of this dataset&apos;s streams</source>
        <translation>%1: keine &lt;stream&gt;.mistakes.json der Streams dieses Datensatzes</translation>
    </message>
    <message>
        <source>Some mistakes were not loaded</source>
        <translation>Einige Fehler wurden nicht geladen</translation>
    </message>
    <message>
        <source>%1: its frames are not the stream&apos;s (&quot;frames&quot; must be &quot;stream&quot;)</source>
        <translation>%1: seine Frames sind nicht die des Streams (&quot;frames&quot; muss &quot;stream&quot; sein)</translation>
    </message>
    <message numerus="yes">
        <source>Mistakes of %n stream(s) loaded from %1</source>
        <translation>
            <numerusform>Fehler von %n Stream aus %1 geladen</numerusform>
            <numerusform>Fehler von %n Streams aus %1 geladen</numerusform>
        </translation>
    </message>
    <message>
        <source>Live action</source>
        <translation>Live-Aktion</translation>
    </message>
    <message>
        <source>Live confidence</source>
        <translation>Live-Konfidenz</translation>
    </message>
    <message>
        <source>Live mode needs a task model: Model &gt; Learn Task Model, or Choose Task Model.</source>
        <translation>Der Live-Modus braucht ein Aufgabenmodell: Modell &gt; Aufgabenmodell lernen, oder Aufgabenmodell wählen.</translation>
    </message>
    <message>
        <source>Live mode needs a causal model: %1 is not causal (its output at a frame uses later frames, so it cannot show what was known at the playhead) and the dataset&apos;s models/ holds none. Train one with `xtas train --causal`.</source>
        <translation>Der Live-Modus braucht ein kausales Modell: %1 ist nicht kausal (seine Ausgabe zu einem Frame nutzt spätere Frames, kann also nicht zeigen, was an der Abspielposition bekannt war), und models/ des Datensatzes enthält keines. Trainieren Sie eines mit `xtas train --causal`.</translation>
    </message>
    <message>
        <source>no bundle is chosen, and it</source>
        <translation>es ist kein Modellpaket gewählt, es</translation>
    </message>
    <message>
        <source>Turn on Live (Ctrl+L) to see the intention as it happens.</source>
        <translation>Schalten Sie Live ein (Strg+L), um die Absicht zu sehen, während sie geschieht.</translation>
    </message>
    <message>
        <source>Live: the ground truth and everything after the playhead are hidden (Ctrl+L ends Live)</source>
        <translation>Live: die Ground Truth und alles nach der Abspielposition sind ausgeblendet (Strg+L beendet Live)</translation>
    </message>
    <message>
        <source>Computing the live view of %1...</source>
        <translation>Live-Ansicht von %1 wird berechnet...</translation>
    </message>
    <message>
        <source>Live view of %1</source>
        <translation>Live-Ansicht von %1</translation>
    </message>
    <message>
        <source>running %1 frame by frame</source>
        <translation>%1 wird Frame für Frame ausgeführt</translation>
    </message>
    <message>
        <source>Mistake span</source>
        <translation>Fehlerbereich</translation>
    </message>
    <message>
        <source>First frame</source>
        <translation>Erster Frame</translation>
    </message>
    <message>
        <source>End frame (exclusive)</source>
        <translation>End-Frame (ausschließlich)</translation>
    </message>
    <message>
        <source>ELAN (*.eaf);;CSV (*.csv);;Label Studio (*.json)</source>
        <translation>ELAN (*.eaf);;CSV (*.csv);;Label Studio (*.json)</translation>
    </message>
    <message>
        <source>Export Annotation &amp;As...</source>
        <translation>Annotation exportieren &amp;als...</translation>
    </message>
    <message>
        <source>Export Annotation (ELAN, CSV, Label Studio)</source>
        <translation>Annotation exportieren (ELAN, CSV, Label Studio)</translation>
    </message>
    <message>
        <source>Import Annotation &amp;From...</source>
        <translation>Annotation importieren &amp;aus...</translation>
    </message>
    <message>
        <source>Import Annotation (ELAN, CSV, Label Studio)</source>
        <translation>Annotation importieren (ELAN, CSV, Label Studio)</translation>
    </message>
    <message>
        <source>Annotation files (*.eaf *.csv *.json);;</source>
        <translation>Annotationsdateien (*.eaf *.csv *.json);;</translation>
    </message>
    <message>
        <source>Not imported</source>
        <translation>Nicht importiert</translation>
    </message>
    <message>
        <source>%1 has no tier with times to import.</source>
        <translation>%1 hat keine Spur mit Zeiten zum Importieren.</translation>
    </message>
    <message>
        <source>Import Annotation</source>
        <translation>Annotation importieren</translation>
    </message>
    <message>
        <source>Tier of %1:</source>
        <translation>Spur von %1:</translation>
    </message>
    <message>
        <source>&amp;Compare with Annotations...</source>
        <translation>Mit Annotationen &amp;vergleichen...</translation>
    </message>
    <message>
        <source>Another Annotator&apos;s Folder (label files or annotations/)</source>
        <translation>Ordner eines anderen Annotators (Label-Dateien oder annotations/)</translation>
    </message>
    <message>
        <source>Close Comparison</source>
        <translation>Vergleich schließen</translation>
    </message>
    <message>
        <source>Open a stream first.</source>
        <translation>Öffnen Sie zuerst einen Stream.</translation>
    </message>
    <message>
        <source>%1: unknown format; the file name must end in .eaf (ELAN), .csv or .json (Label Studio)</source>
        <translation>%1: unbekanntes Format; der Dateiname muss auf .eaf (ELAN), .csv oder .json (Label Studio) enden</translation>
    </message>
    <message>
        <source>Import %1</source>
        <translation>%1 importieren</translation>
    </message>
    <message>
        <source>Imported %1: %2</source>
        <translation>%1 importiert: %2</translation>
    </message>
    <message>
        <source>unlabelled frames</source>
        <translation>unbeschriftete Frames</translation>
    </message>
    <message>
        <source>%1: no label files or annotation documents</source>
        <translation>%1: keine Label-Dateien oder Annotationsdokumente</translation>
    </message>
    <message>
        <source>Cannot compare</source>
        <translation>Vergleich nicht möglich</translation>
    </message>
    <message numerus="yes">
        <source>Comparing with %1 (%n stream(s))</source>
        <translation>
            <numerusform>Vergleich mit %1 (%n Stream)</numerusform>
            <numerusform>Vergleich mit %1 (%n Streams)</numerusform>
        </translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Comparison&lt;/b&gt;: %1&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Vergleich&lt;/b&gt;: %1&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Comparison&lt;/b&gt;: %1 has %2 frames, this stream %3&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Vergleich&lt;/b&gt;: %1 hat %2 Frames, dieser Stream %3&lt;/p&gt;</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Agreement with %1&lt;/b&gt;: %2 frames are unlabelled here; the measures need every frame labelled&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Übereinstimmung mit %1&lt;/b&gt;: %2 Frames sind hier unbeschriftet; die Maße brauchen jeden Frame beschriftet&lt;/p&gt;</translation>
    </message>
    <message numerus="yes">
        <source>&lt;p&gt;&lt;b&gt;Agreement with %1&lt;/b&gt;: Acc %2, kappa %3, Edit %4, F1@50 %5&lt;br&gt;%n disagreeing span(s)&lt;/p&gt;</source>
        <translation>
            <numerusform>&lt;p&gt;&lt;b&gt;Übereinstimmung mit %1&lt;/b&gt;: Acc %2, Kappa %3, Edit %4, F1@50 %5&lt;br&gt;%n abweichender Bereich&lt;/p&gt;</numerusform>
            <numerusform>&lt;p&gt;&lt;b&gt;Übereinstimmung mit %1&lt;/b&gt;: Acc %2, Kappa %3, Edit %4, F1@50 %5&lt;br&gt;%n abweichende Bereiche&lt;/p&gt;</numerusform>
        </translation>
    </message>
    <message>
        <source>n/a</source>
        <translation>n. v.</translation>
    </message>
    <message>
        <source>Compared (%1)</source>
        <translation>Verglichen (%1)</translation>
    </message>
    <message>
        <source>Disagreement</source>
        <translation>Abweichung</translation>
    </message>
    <message>
        <source>&lt;b&gt;Frame %1&lt;/b&gt; of %2 (%3; demonstration frame %4)</source>
        <translation>&lt;b&gt;Frame %1&lt;/b&gt; von %2 (%3; Demonstrations-Frame %4)</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Ground truth&lt;/b&gt;: %1&lt;br&gt;segment %2 of %3, frames %4 to %5 (end excl.; %6 frames, %7 s)&lt;br&gt;%8%9&lt;/p&gt;</source>
        <translation>&lt;p&gt;&lt;b&gt;Ground Truth&lt;/b&gt;: %1&lt;br&gt;Segment %2 von %3, Frames %4 bis %5 (Ende ausschl.; %6 Frames, %7 s)&lt;br&gt;%8%9&lt;/p&gt;</translation>
    </message>
    <message>
        <source>Model: %1 (not calibrated: no prediction sets or set sizes; calibrate it with xtas calibrate, or choose a calibration split when fine-tuning)</source>
        <translation>Modell: %1 (nicht kalibriert: keine Vorhersagemengen oder Mengengrößen; kalibrieren Sie es mit xtas calibrate oder wählen Sie beim Feinabstimmen eine Kalibrierungs-Teilmenge)</translation>
    </message>
    <message>
        <source>%1 is trained (not calibrated: no prediction sets). Use it for inference now?</source>
        <translation>%1 ist trainiert (nicht kalibriert: keine Vorhersagemengen). Jetzt für die Inferenz verwenden?</translation>
    </message>
    <message>
        <source>Calibrate %1</source>
        <translation>%1 kalibrieren</translation>
    </message>
    <message>
        <source>%1 is trained and calibrated. Use it for inference now?</source>
        <translation>%1 ist trainiert und kalibriert. Jetzt für die Inferenz verwenden?</translation>
    </message>
    <message>
        <source>%1 is trained, but its calibration failed (see the Jobs panel): it has no prediction sets. Use it for inference now?</source>
        <translation>%1 ist trainiert, aber die Kalibrierung ist fehlgeschlagen (siehe Bereich Aufträge): es hat keine Vorhersagemengen. Jetzt für die Inferenz verwenden?</translation>
    </message>
    <message>
        <source>Start from the readable part (%1 of %2 frames labelled)</source>
        <translation>Mit dem lesbaren Teil beginnen (%1 von %2 Frames beschriftet)</translation>
    </message>
    <message>
        <source>Start from the readable part of %1</source>
        <translation>Mit dem lesbaren Teil von %1 beginnen</translation>
    </message>
    <message>
        <source>Start from the prediction</source>
        <translation>Mit der Vorhersage beginnen</translation>
    </message>
    <message>
        <source>Start empty</source>
        <translation>Leer beginnen</translation>
    </message>
    <message>
        <source>The label file cannot be used</source>
        <translation>Die Label-Datei ist nicht verwendbar</translation>
    </message>
    <message>
        <source>%1

Start the annotation of %2 another way? The label file stays as it is; saving writes annotations/%2.json.</source>
        <translation>%1

Die Annotation von %2 anders beginnen? Die Label-Datei bleibt, wie sie ist; Speichern schreibt annotations/%2.json.</translation>
    </message>
    <message>
        <source>Open &amp;Recent</source>
        <translation>&amp;Zuletzt geöffnet</translation>
    </message>
    <message>
        <source>Undone: %1</source>
        <translation>Rückgängig gemacht: %1</translation>
    </message>
    <message>
        <source>Redone: %1</source>
        <translation>Wiederhergestellt: %1</translation>
    </message>
    <message>
        <source>Could not reopen %1: %2</source>
        <translation>%1 konnte nicht wieder geöffnet werden: %2</translation>
    </message>
    <message>
        <source>Reopened %1 where you left it</source>
        <translation>%1 dort wieder geöffnet, wo Sie aufgehört haben</translation>
    </message>
    <message>
        <source>Space plays, S splits at the playhead, a digit relabels, Ctrl+S saves; every stream is in the browser on the left.</source>
        <translation>Leertaste spielt ab, S teilt am Abspielkopf, eine Ziffer beschriftet neu, Strg+S speichert; alle Streams stehen links im Browser.</translation>
    </message>
    <message>
        <source>The folder no longer exists</source>
        <translation>Der Ordner existiert nicht mehr</translation>
    </message>
    <message>
        <source>Clear Recent Datasets</source>
        <translation>Liste der zuletzt geöffneten Datensätze leeren</translation>
    </message>
    <message>
        <source>Timeline position</source>
        <translation>Position in der Zeitleiste</translation>
    </message>
    <message>
        <source>Unsaved changes to %1 were autosaved at %2 but never saved (the workbench closed unexpectedly).</source>
        <translation>Ungespeicherte Änderungen an %1 wurden um %2 automatisch gesichert, aber nie gespeichert (die Workbench wurde unerwartet beendet).</translation>
    </message>
    <message>
        <source>Recover</source>
        <translation>Wiederherstellen</translation>
    </message>
    <message>
        <source>Discard</source>
        <translation>Verwerfen</translation>
    </message>
    <message>
        <source>Later</source>
        <translation>Später</translation>
    </message>
    <message>
        <source>Active model</source>
        <translation>Aktives Modell</translation>
    </message>
    <message>
        <source>No model</source>
        <translation>Kein Modell</translation>
    </message>
    <message>
        <source>Choose a model bundle in the Model menu</source>
        <translation>Wählen Sie im Menü Modell ein Modell-Bundle</translation>
    </message>
    <message>
        <source>Model: %1 (not calibrated)</source>
        <translation>Modell: %1 (nicht kalibriert)</translation>
    </message>
    <message>
        <source>%1 still running or queued:
%2

They belong to this dataset. Cancel them? (A cancelled training run keeps its last epoch.)</source>
        <translation>%1 laufen noch oder warten:
%2

Sie gehören zu diesem Datensatz. Abbrechen? (Ein abgebrochenes Training behält seine letzte Epoche.)</translation>
    </message>
    <message>
        <source>Closing once the cancelled jobs have ended...</source>
        <translation>Wird geschlossen, sobald die abgebrochenen Aufträge beendet sind...</translation>
    </message>
    <message numerus="yes">
        <source>Accepted %n suggestion(s)</source>
        <translation>
            <numerusform>%n Vorschlag übernommen</numerusform>
            <numerusform>%n Vorschläge übernommen</numerusform>
        </translation>
    </message>
    <message>
        <source>&amp;Approve Stream</source>
        <translation>Stream fr&amp;eigeben</translation>
    </message>
    <message>
        <source>No annotation open to mark: select a stream first</source>
        <translation>Keine Annotation zum Markieren geöffnet: Wählen Sie zuerst einen Stream</translation>
    </message>
    <message>
        <source>in progress</source>
        <translation>in Bearbeitung</translation>
    </message>
    <message>
        <source>done</source>
        <translation>fertig</translation>
    </message>
    <message>
        <source>approved</source>
        <translation>freigegeben</translation>
    </message>
    <message>
        <source>&lt;p&gt;&lt;b&gt;Annotation&lt;/b&gt;: %1</source>
        <translation>&lt;p&gt;&lt;b&gt;Annotation&lt;/b&gt;: %1</translation>
    </message>
    <message>
        <source>Mark Stream Do&amp;ne</source>
        <translation>Stream als &amp;fertig markieren</translation>
    </message>
    <message>
        <source>Live model: %1</source>
        <translation>Live-Modell: %1</translation>
    </message>
    <message>
        <source>Live model: %1 (not calibrated)</source>
        <translation>Live-Modell: %1 (nicht kalibriert)</translation>
    </message>
    <message>
        <source>%1 runs Live (it is causal); %2 is the model for everything else</source>
        <translation>%1 läuft im Live-Modus (es ist kausal); %2 ist das Modell für alles andere</translation>
    </message>
    <message>
        <source>%1 — %2</source>
        <translation>%1 — %2</translation>
    </message>
    <message>
        <source>&amp;Messages...</source>
        <translation>&amp;Meldungen...</translation>
    </message>
</context>
<context>
    <name>xtas::NowNextPanel</name>
    <message>
        <source>Now and next</source>
        <translation>Jetzt und als Nächstes</translation>
    </message>
    <message>
        <source>Alerts</source>
        <translation>Warnungen</translation>
    </message>
    <message>
        <source>&lt;b&gt;Alerts so far&lt;/b&gt;</source>
        <translation>&lt;b&gt;Bisherige Warnungen&lt;/b&gt;</translation>
    </message>
    <message>
        <source>Turn on Live (Ctrl+L) to see the intention as it happens.</source>
        <translation>Schalten Sie Live ein (Strg+L), um die Absicht zu sehen, während sie geschieht.</translation>
    </message>
    <message numerus="yes">
        <source>and %n more</source>
        <translation>
            <numerusform>und %n weiteres</numerusform>
            <numerusform>und %n weitere</numerusform>
        </translation>
    </message>
    <message>
        <source>none</source>
        <translation>keiner</translation>
    </message>
    <message>
        <source>&lt;b&gt;Now&lt;/b&gt; (frame %1): &lt;b&gt;%2&lt;/b&gt;, confidence %3&lt;br&gt;set: %4&lt;br&gt;step: &lt;b&gt;%5&lt;/b&gt;</source>
        <translation>&lt;b&gt;Jetzt&lt;/b&gt; (Frame %1): &lt;b&gt;%2&lt;/b&gt;, Konfidenz %3&lt;br&gt;Menge: %4&lt;br&gt;Schritt: &lt;b&gt;%5&lt;/b&gt;</translation>
    </message>
    <message>
        <source>&lt;b&gt;Next&lt;/b&gt;: &lt;b&gt;%1&lt;/b&gt;, p %2, in about %3 s (%4 frames)&lt;br&gt;set: %5</source>
        <translation>&lt;b&gt;Als Nächstes&lt;/b&gt;: &lt;b&gt;%1&lt;/b&gt;, p %2, in etwa %3 s (%4 Frames)&lt;br&gt;Menge: %5</translation>
    </message>
    <message>
        <source>&lt;b&gt;Intention&lt;/b&gt;: %1</source>
        <translation>&lt;b&gt;Absicht&lt;/b&gt;: %1</translation>
    </message>
    <message>
        <source>unknown</source>
        <translation>unbekannt</translation>
    </message>
    <message>
        <source>frame %1: %2 - %3</source>
        <translation>Frame %1: %2 - %3</translation>
    </message>
</context>
<context>
    <name>xtas::ProcessJob</name>
    <message>
        <source>%1 could not be started: %2</source>
        <translation>%1 konnte nicht gestartet werden: %2</translation>
    </message>
    <message>
        <source>%1 crashed%2</source>
        <translation>%1 abgestürzt%2</translation>
    </message>
    <message>
        <source>%1 exited with code %2</source>
        <translation>%1 mit Code %2 beendet</translation>
    </message>
    <message>
        <source>running</source>
        <translation>läuft</translation>
    </message>
    <message>
        <source>cancelling</source>
        <translation>wird abgebrochen</translation>
    </message>
</context>
<context>
    <name>xtas::ReviewPanel</name>
    <message>
        <source>pending</source>
        <translation>offen</translation>
    </message>
    <message>
        <source>accepted</source>
        <translation>übernommen</translation>
    </message>
    <message>
        <source>rejected</source>
        <translation>abgelehnt</translation>
    </message>
    <message>
        <source>relabelled</source>
        <translation>neu beschriftet</translation>
    </message>
    <message>
        <source>Whole split</source>
        <translation>Ganze Teilmenge</translation>
    </message>
    <message>
        <source>Review queue</source>
        <translation>Prüfliste</translation>
    </message>
    <message>
        <source>Flagged segments</source>
        <translation>Markierte Segmente</translation>
    </message>
    <message>
        <source>The VLM&apos;s raw answer appears here (Q asks it).</source>
        <translation>Hier erscheint die Rohantwort des VLM (Q fragt es).</translation>
    </message>
    <message>
        <source>set-safe (no ground truth needed)</source>
        <translation>set-safe (ohne Ground Truth)</translation>
    </message>
    <message>
        <source>edit-safe (audit: needs ground truth)</source>
        <translation>edit-safe (Prüfung: benötigt Ground Truth)</translation>
    </message>
    <message>
        <source>before</source>
        <translation>davor</translation>
    </message>
    <message>
        <source>flagged</source>
        <translation>markiert</translation>
    </message>
    <message>
        <source>after</source>
        <translation>danach</translation>
    </message>
    <message>
        <source>Accept (A)</source>
        <translation>Übernehmen (A)</translation>
    </message>
    <message>
        <source>Reject (R)</source>
        <translation>Ablehnen (R)</translation>
    </message>
    <message>
        <source>Relabel (E)</source>
        <translation>Neu beschriften (E)</translation>
    </message>
    <message>
        <source>Ask VLM (Q)</source>
        <translation>VLM fragen (Q)</translation>
    </message>
    <message>
        <source>Accept All...</source>
        <translation>Alle übernehmen...</translation>
    </message>
    <message>
        <source>Rule</source>
        <translation>Regel</translation>
    </message>
    <message>
        <source>Accept</source>
        <translation>Übernehmen</translation>
    </message>
    <message>
        <source>Reject</source>
        <translation>Ablehnen</translation>
    </message>
    <message>
        <source>Relabel</source>
        <translation>Neu beschriften</translation>
    </message>
    <message>
        <source>Ask VLM</source>
        <translation>VLM fragen</translation>
    </message>
    <message>
        <source>Next</source>
        <translation>Nächstes</translation>
    </message>
    <message>
        <source>Previous</source>
        <translation>Vorheriges</translation>
    </message>
    <message>
        <source>%1  %2-%3  %4</source>
        <translation>%1  %2-%3  %4</translation>
    </message>
    <message>
        <source>  set %1</source>
        <translation>  Menge %1</translation>
    </message>
    <message>
        <source>  conf %1</source>
        <translation>  Konf. %1</translation>
    </message>
    <message>
        <source>  -&gt; %1</source>
        <translation>  -&gt; %1</translation>
    </message>
    <message>
        <source>%1 of %2 reviewed</source>
        <translation>%1 von %2 geprüft</translation>
    </message>
    <message>
        <source>No flagged segments: run inference (Model menu) or load predictions.</source>
        <translation>Keine markierten Segmente: Inferenz ausführen (Menü Modell) oder Vorhersagen laden.</translation>
    </message>
    <message>
        <source>no video</source>
        <translation>kein Video</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;, frames %2-%3 (%4 frames)&lt;br&gt;predicted: &lt;b&gt;%5&lt;/b&gt;, mean confidence %6%7</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;, Frames %2-%3 (%4 Frames)&lt;br&gt;vorhergesagt: &lt;b&gt;%5&lt;/b&gt;, mittlere Konfidenz %6%7</translation>
    </message>
    <message>
        <source>, short</source>
        <translation>, kurz</translation>
    </message>
    <message>
        <source>&lt;br&gt;conformal set (mean size %1): %2</source>
        <translation>&lt;br&gt;Konforme Menge (mittlere Größe %1): %2</translation>
    </message>
    <message>
        <source>&lt;br&gt;VLM suggests: &lt;b&gt;%1&lt;/b&gt;%2</source>
        <translation>&lt;br&gt;VLM schlägt vor: &lt;b&gt;%1&lt;/b&gt;%2</translation>
    </message>
    <message>
        <source> (kept by the acceptance rule)</source>
        <translation> (von der Übernahmeregel behalten)</translation>
    </message>
    <message>
        <source>&lt;br&gt;VLM: no suggestion yet</source>
        <translation>&lt;br&gt;VLM: noch kein Vorschlag</translation>
    </message>
    <message>
        <source>&lt;br&gt;decision: %1</source>
        <translation>&lt;br&gt;Entscheidung: %1</translation>
    </message>
    <message>
        <source>&lt;br&gt;ground truth now: &lt;b&gt;%1&lt;/b&gt;</source>
        <translation>&lt;br&gt;Ground Truth jetzt: &lt;b&gt;%1&lt;/b&gt;</translation>
    </message>
    <message>
        <source>&lt;br&gt;ground truth now: unlabelled</source>
        <translation>&lt;br&gt;Ground Truth jetzt: unbeschriftet</translation>
    </message>
    <message>
        <source>span edited</source>
        <translation>Bereich geändert</translation>
    </message>
    <message>
        <source>%1  %2-%3  mistake: %4  score %5</source>
        <translation>%1  %2-%3  Fehler: %4  Wert %5</translation>
    </message>
    <message>
        <source>confirmed</source>
        <translation>bestätigt</translation>
    </message>
    <message>
        <source>dismissed</source>
        <translation>verworfen</translation>
    </message>
    <message>
        <source>start</source>
        <translation>Anfang</translation>
    </message>
    <message>
        <source>raised</source>
        <translation>gemeldet</translation>
    </message>
    <message>
        <source>end</source>
        <translation>Ende</translation>
    </message>
    <message>
        <source>&lt;b&gt;%1&lt;/b&gt;, frames %2-%3: &lt;b&gt;%4&lt;/b&gt; (score %5), raised at frame %6&lt;br&gt;%7</source>
        <translation>&lt;b&gt;%1&lt;/b&gt;, Frames %2-%3: &lt;b&gt;%4&lt;/b&gt; (Wert %5), gemeldet bei Frame %6&lt;br&gt;%7</translation>
    </message>
    <message>
        <source>&lt;br&gt;step: %1%2</source>
        <translation>&lt;br&gt;Schritt: %1%2</translation>
    </message>
    <message>
        <source> (with %1)</source>
        <translation> (mit %1)</translation>
    </message>
    <message>
        <source>&lt;br&gt;A confirms it into the annotation, R dismisses it, E edits its span.&lt;br&gt;decision: %1</source>
        <translation>&lt;br&gt;A übernimmt ihn in die Annotation, R verwirft ihn, E ändert seinen Bereich.&lt;br&gt;Entscheidung: %1</translation>
    </message>
    <message>
        <source>The model is not calibrated: it has no prediction sets to check suggestions against</source>
        <translation>Das Modell ist nicht kalibriert: es hat keine Vorhersagemengen, an denen Vorschläge geprüft werden könnten</translation>
    </message>
</context>
<context>
    <name>xtas::SegmentTrackModel</name>
    <message>
        <source>(unlabelled)</source>
        <translation>(unbeschriftet)</translation>
    </message>
    <message>
        <source>human</source>
        <translation>Mensch</translation>
    </message>
    <message>
        <source>model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>VLM</source>
        <translation>VLM</translation>
    </message>
    <message>
        <source>import</source>
        <translation>Import</translation>
    </message>
    <message>
        <source>Start</source>
        <translation>Anfang</translation>
    </message>
    <message>
        <source>Frames</source>
        <translation>Frames</translation>
    </message>
    <message>
        <source>Label</source>
        <translation>Label</translation>
    </message>
    <message>
        <source>Source</source>
        <translation>Quelle</translation>
    </message>
    <message>
        <source>Author</source>
        <translation>Autor</translation>
    </message>
    <message>
        <source>Frames of this stream, counted from 0; the end is the first frame after the segment</source>
        <translation>Frames dieses Streams, ab 0 gezählt; das Ende ist der erste Frame nach dem Segment</translation>
    </message>
    <message>
        <source>End (excl.)</source>
        <translation>Ende (ausschl.)</translation>
    </message>
</context>
<context>
    <name>xtas::SettingsDialog</name>
    <message>
        <source>Settings</source>
        <translation>Einstellungen</translation>
    </message>
    <message>
        <source> s</source>
        <translation> s</translation>
    </message>
    <message>
        <source>all cores (%1)</source>
        <translation>alle Kerne (%1)</translation>
    </message>
    <message>
        <source>off</source>
        <translation>aus</translation>
    </message>
    <message>
        <source>System default</source>
        <translation>Systemstandard</translation>
    </message>
    <message>
        <source>Vision-language model (OpenAI-compatible server)</source>
        <translation>Vision-Language-Modell (OpenAI-kompatibler Server)</translation>
    </message>
    <message>
        <source>Endpoint</source>
        <translation>Endpunkt</translation>
    </message>
    <message>
        <source>Model</source>
        <translation>Modell</translation>
    </message>
    <message>
        <source>Max answer tokens</source>
        <translation>Max. Antwort-Tokens</translation>
    </message>
    <message>
        <source>Temperature</source>
        <translation>Temperatur</translation>
    </message>
    <message>
        <source>Timeout</source>
        <translation>Zeitlimit</translation>
    </message>
    <message>
        <source>API key: taken from XTAS_VLM_API_KEY (set).</source>
        <translation>API-Schlüssel: aus XTAS_VLM_API_KEY (gesetzt).</translation>
    </message>
    <message>
        <source>API key: set XTAS_VLM_API_KEY in the environment if the server needs one; it is never stored.</source>
        <translation>API-Schlüssel: XTAS_VLM_API_KEY in der Umgebung setzen, falls der Server einen braucht; er wird nie gespeichert.</translation>
    </message>
    <message>
        <source>General</source>
        <translation>Allgemein</translation>
    </message>
    <message>
        <source>Torch threads</source>
        <translation>Torch-Threads</translation>
    </message>
    <message>
        <source>Autosave every</source>
        <translation>Automatisch sichern alle</translation>
    </message>
    <message>
        <source>Language (after restart)</source>
        <translation>Sprache (nach Neustart)</translation>
    </message>
    <message>
        <source>your name (no login name is set)</source>
        <translation>Ihr Name (kein Anmeldename gesetzt)</translation>
    </message>
    <message>
        <source>empty: the login name, %1</source>
        <translation>leer: der Anmeldename, %1</translation>
    </message>
    <message>
        <source>Recorded as the author of every segment you edit</source>
        <translation>Wird als Autor jedes Segments gespeichert, das Sie bearbeiten</translation>
    </message>
    <message>
        <source>Annotator</source>
        <translation>Annotator</translation>
    </message>
</context>
<context>
    <name>xtas::StatusLine</name>
    <message>
        <source>Click for the earlier messages (View &gt; Messages)</source>
        <translation>Klicken für die früheren Meldungen (Ansicht &gt; Meldungen)</translation>
    </message>
    <message>
        <source>Messages</source>
        <translation>Meldungen</translation>
    </message>
</context>
<context>
    <name>xtas::ThreadJob</name>
    <message>
        <source>cancelling</source>
        <translation>wird abgebrochen</translation>
    </message>
</context>
<context>
    <name>xtas::TimelineWidget</name>
    <message>
        <source>Timeline</source>
        <translation>Zeitleiste</translation>
    </message>
    <message>
        <source>frame %1</source>
        <translation>Frame %1</translation>
    </message>
    <message>
        <source>unlabelled</source>
        <translation>unbeschriftet</translation>
    </message>
    <message>
        <source>frames %1-%2 (%3 frames, %4 s)</source>
        <translation>Frames %1-%2 (%3 Frames, %4 s)</translation>
    </message>
    <message>
        <source>%1 by %2</source>
        <translation>%1 von %2</translation>
    </message>
    <message>
        <source>%1 at frame %2: %3</source>
        <translation>%1 bei Frame %2: %3</translation>
    </message>
</context>
<context>
    <name>xtas::TrainJob</name>
    <message>
        <source>epoch %1/%2, loss %3, %4 left</source>
        <translation>Epoche %1/%2, Verlust %3, noch %4</translation>
    </message>
    <message>
        <source>%1 min</source>
        <translation>%1 min</translation>
    </message>
    <message>
        <source>%1 s</source>
        <translation>%1 s</translation>
    </message>
</context>
<context>
    <name>xtas::TrainingCurves</name>
    <message>
        <source>Training curves</source>
        <translation>Trainingskurven</translation>
    </message>
    <message>
        <source>Loss and accuracy appear here after the first epoch.</source>
        <translation>Verlust und Genauigkeit erscheinen hier nach der ersten Epoche.</translation>
    </message>
    <message>
        <source>epoch 1</source>
        <translation>Epoche 1</translation>
    </message>
    <message>
        <source>epoch %1</source>
        <translation>Epoche %1</translation>
    </message>
    <message>
        <source>loss %1  train acc %2%</source>
        <translation>Verlust %1  Train.-Gen. %2%</translation>
    </message>
    <message>
        <source>  val acc %1%</source>
        <translation>  Val.-Gen. %1%</translation>
    </message>
    <message>
        <source>loss</source>
        <translation>Loss</translation>
    </message>
    <message>
        <source>val loss</source>
        <translation>Val.-Loss</translation>
    </message>
    <message>
        <source>train acc</source>
        <translation>Train.-Acc</translation>
    </message>
    <message>
        <source>val acc</source>
        <translation>Val.-Acc</translation>
    </message>
</context>
<context>
    <name>xtas::VideoPanel</name>
    <message>
        <source>Synchronised views</source>
        <translation>Synchronisierte Ansichten</translation>
    </message>
    <message>
        <source>%1 has no video</source>
        <translation>%1 hat kein Video</translation>
    </message>
    <message>
        <source>%1 view</source>
        <translation>Ansicht %1</translation>
    </message>
    <message>
        <source>%1  frame %2</source>
        <translation>%1  Frame %2</translation>
    </message>
    <message>
        <source>no frame at this time (the %1 view covers demonstration frames %2-%3)</source>
        <translation>kein Frame zu dieser Zeit (Ansicht %1 umfasst Demonstrations-Frames %2-%3)</translation>
    </message>
</context>
<context>
    <name>xtas::WorkbenchSession</name>
    <message>
        <source>skipped step</source>
        <translation>übersprungener Schritt</translation>
    </message>
    <message>
        <source>repeated</source>
        <translation>wiederholt</translation>
    </message>
    <message>
        <source>out of order</source>
        <translation>falsche Reihenfolge</translation>
    </message>
    <message>
        <source>unusual duration</source>
        <translation>ungewöhnliche Dauer</translation>
    </message>
    <message>
        <source>unexpected</source>
        <translation>unerwartet</translation>
    </message>
    <message>
        <source>%1 is not a model bundle (no model.json)</source>
        <translation>%1 ist kein Modellpaket (keine model.json)</translation>
    </message>
    <message>
        <source>The prediction of %1 is shown but not kept: %2</source>
        <translation>Die Vorhersage von %1 wird angezeigt, aber nicht aufbewahrt: %2</translation>
    </message>
    <message>
        <source>%1: no predictions for any stream of this dataset (expected &lt;stream&gt;.txt or &lt;stream&gt;.logits.npy)</source>
        <translation>%1: keine Vorhersagen für einen Stream dieses Datensatzes (erwartet: &lt;stream&gt;.txt oder &lt;stream&gt;.logits.npy)</translation>
    </message>
    <message>
        <source>There is no review item %1 (the queue has %2)</source>
        <translation>Es gibt kein Prüfelement %1 (die Warteschlange hat %2)</translation>
    </message>
    <message>
        <source>No VLM suggestion for this segment: Q asks the VLM, E relabels by hand.</source>
        <translation>Kein VLM-Vorschlag für dieses Segment: Q fragt das VLM, E beschriftet manuell neu.</translation>
    </message>
    <message>
        <source>Accept VLM suggestion %1 for frames %2-%3</source>
        <translation>VLM-Vorschlag %1 für Frames %2-%3 übernehmen</translation>
    </message>
    <message>
        <source>Reject the suggestion for frames %1-%2</source>
        <translation>Vorschlag für Frames %1-%2 ablehnen</translation>
    </message>
    <message>
        <source>There is no class %1 (the vocabulary has %2)</source>
        <translation>Es gibt keine Klasse %1 (das Vokabular hat %2)</translation>
    </message>
    <message>
        <source>Relabel frames %1-%2 as %3</source>
        <translation>Frames %1-%2 als %3 neu beschriften</translation>
    </message>
    <message>
        <source>Review item %1 is not a mistake</source>
        <translation>Prüfelement %1 ist kein Fehler</translation>
    </message>
    <message>
        <source>This mistake is confirmed already (Undo takes it back).</source>
        <translation>Dieser Fehler ist bereits bestätigt (Rückgängig nimmt es zurück).</translation>
    </message>
    <message>
        <source>Confirm %1 at frames %2-%3</source>
        <translation>%1 bei Frames %2-%3 bestätigen</translation>
    </message>
    <message>
        <source>Dismiss %1 at frames %2-%3</source>
        <translation>%1 bei Frames %2-%3 verwerfen</translation>
    </message>
    <message>
        <source>%1: %2 of %3 kept, Edit of the prediction %4 -&gt; %5</source>
        <translation>%1: %2 von %3 behalten, Edit der Vorhersage %4 -&gt; %5</translation>
    </message>
    <message>
        <source>%1: %2 of %3 kept (no ground truth: Edit unknown)</source>
        <translation>%1: %2 von %3 behalten (keine Ground Truth: Edit unbekannt)</translation>
    </message>
    <message>
        <source>edit-safe needs ground truth; skipped: %1</source>
        <translation>edit-safe benötigt Ground Truth; übersprungen: %1</translation>
    </message>
    <message>
        <source>The review queue changed (%1 is gone): nothing was written; plan Accept All again</source>
        <translation>Die Prüfwarteschlange hat sich geändert (%1 fehlt): Nichts wurde geschrieben; planen Sie „Alle übernehmen“ erneut</translation>
    </message>
    <message>
        <source>Nothing was written: %1</source>
        <translation>Nichts wurde geschrieben: %1</translation>
    </message>
    <message>
        <source>Nothing was written: %1 frames %2-%3: %4</source>
        <translation>Nichts wurde geschrieben: %1 Frames %2-%3: %4</translation>
    </message>
    <message numerus="yes">
        <source>Accept %n VLM suggestion(s) (%1)</source>
        <translation>
            <numerusform>%n VLM-Vorschlag übernehmen (%1)</numerusform>
            <numerusform>%n VLM-Vorschläge übernehmen (%1)</numerusform>
        </translation>
    </message>
    <message>
        <source>The predictions are shown but not kept: %1</source>
        <translation>Die Vorhersagen werden angezeigt, aber nicht aufbewahrt: %1</translation>
    </message>
    <message>
        <source>%1 (its streams are shown with temperature 1)</source>
        <translation>%1 (ihre Streams werden mit Temperatur 1 angezeigt)</translation>
    </message>
</context>
</TS>
